#!/bin/sh
# Runs inside xvfb-run (tests/test_gui.cpp): a press made the moment the cursor arrives over the
# camera inset (no frame in between), where the ground lies behind it, then one in the open view.
# The first belongs to the inset, the second to the view: the recording holds one click.
# Usage: gui_inset_click.sh DRONESIM SCENE RECORDING OUT_DIR
set -eu
bin=$1 scene=$2 rec=$3 out=$4
. "$(dirname "$0")/gui_lib.sh"
sleep 3  # frames enough for the inset to be up (under the sanitizers a frame is slow)
xdotool mousemove 160 300 mousedown 1; sleep 0.15; xdotool mouseup 1; sleep 0.5
xdotool mousemove 600 450; sleep 0.3; hold 1
sleep 0.5; key Escape
wait "$pid"
