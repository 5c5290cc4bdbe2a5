#!/bin/sh
# A translator that fails with a message on standard error.
echo "failing.sh: cannot translate $1" >&2
exit 3
