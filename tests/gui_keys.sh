#!/bin/sh
# Runs inside xvfb-run (tests/test_gui.cpp): the help overlay, the camera limits and the
# no-shortcuts-while-typing rule, driven with synthetic input (xdotool), F12 screenshots into
# OUT_DIR: F1 (screenshot 1, the overlay), F1 again, a long right-drag upwards that would take the
# eye under the ground (screenshot 2), then typing "2 2 1.5" (spaces: the pause shortcut, were
# they not typed) into the panel's target field, Enter (a target set), "a" (select all) after
# it, Enter (refused: not a number), and Esc.
# Usage: gui_keys.sh DRONESIM SCENE RECORDING OUT_DIR
set -eu
bin=$1 scene=$2 rec=$3 out=$4
. "$(dirname "$0")/gui_lib.sh"
xdotool mousemove 300 200; sleep 0.2
key F1; sleep 0.3; key F12; key F1
xdotool mousedown 3; for y in 190 150 110 70 30 5; do xdotool mousemove 300 $y; sleep 0.08; done; xdotool mouseup 3; sleep 0.5
key F12
field() { xdotool mousemove 800 387; sleep 0.2; xdotool mousedown 1; sleep 0.15; xdotool mouseup 1; sleep 0.3; }
field; xdotool keydown ctrl; xdotool keydown a; sleep 0.15; xdotool keyup a; xdotool keyup ctrl; sleep 0.2
xdotool type --delay 120 "2 2 1.5"; sleep 0.2; key Return
field; key End; key a; key Return
sleep 0.5; key Escape
wait "$pid"
