#!/bin/sh
# Runs inside xvfb-run (tests/test_gui.cpp): opens `dronesim gui`, records a session driven by
# synthetic input (xdotool): a click in the 3D view, a shift-click waypoint, pause and resume,
# a wheel zoom and a right-drag orbit, then a click made with the moved camera, and Esc.
# Usage: gui_session.sh DRONESIM SCENE RECORDING OUT_DIR
set -eu
bin=$1 scene=$2 rec=$3 out=$4
. "$(dirname "$0")/gui_lib.sh"
xdotool mousemove 520 330; sleep 0.3; hold 1
xdotool keydown shift; xdotool mousemove 600 300; sleep 0.3; hold 1; xdotool keyup shift
key space; sleep 0.5; key space
xdotool mousemove 300 300; sleep 0.2; hold 4
xdotool mousedown 3; for x in 310 320 330 340; do xdotool mousemove $x 300; sleep 0.08; done; xdotool mouseup 3; sleep 0.3
xdotool mousemove 470 420; sleep 0.3; hold 1
sleep 1; key Escape  # quits (the recording gets its end line); --max-frames is only a safety net
wait "$pid"
