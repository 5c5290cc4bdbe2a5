#!/bin/sh
# A deliberately broken translator: prints something that is not an automaton.
echo "HOA: v1"
echo "States: two"
