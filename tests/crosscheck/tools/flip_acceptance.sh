#!/bin/sh
# A deliberately wrong translator: tlmp's automaton with every state's acceptance flipped.
# Usage: flip_acceptance.sh TLMP FORMULA
"$1" translate "$2" | awk '/^State: [0-9]+ \{0\}$/ { print $1, $2; next } /^State: [0-9]+$/ { print $0, "{0}"; next } { print }'
