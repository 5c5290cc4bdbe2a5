#!/bin/sh
# A deliberately wrong translator for the crosscheck tests: tlmp's automaton for the formula
# ($2, Spot syntax) without its first edge. Usage: drop_edge.sh TLMP FORMULA
"$1" translate "$2" | awk 'body && !dropped && /^\[/ { dropped = 1; next } /--BODY--/ { body = 1 } { print }'
