#!/bin/sh
# A correct translator for one formula, 'GF p0 & GF p1', printing Spot's generalised Büchi
# automaton (ltl2tgba's default output) with implicit labels, and its negation with an alias
# and transition-based marks; any other formula fails. Usage: generalized.sh FORMULA
case "$1" in
  'GFp0 & GFp1') ;;
  '!(GFp0 & GFp1)')
    cat <<'HOA'
HOA: v1
States: 3
Start: 0
AP: 2 "p0" "p1"
Alias: @n0 !0
acc-name: Buchi
Acceptance: 1 Inf(0)
--BODY--
State: 0
[t] 0
[@n0] 1
[!1] 2
State: 1
[@n0] 1 {0}
State: 2
[!1] 2 {0}
--END--
HOA
    exit 0 ;;
  *) echo "generalized.sh: only GFp0 & GFp1" >&2; exit 1 ;;
esac
cat <<'HOA'
HOA: v1
name: "GFp0 & GFp1"
States: 1
Start: 0
AP: 2 "p0" "p1"
acc-name: generalized-Buchi 2
Acceptance: 2 Inf(0)&Inf(1)
properties: implicit-labels trans-acc
--BODY--
State: 0
0 0 {0} 0 {1} 0 {0 1}
--END--
HOA
