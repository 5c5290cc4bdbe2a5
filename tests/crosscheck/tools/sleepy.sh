#!/bin/sh
# A translator that never finishes (the time-out must kill it and its children).
sleep 300 &
sleep 300
