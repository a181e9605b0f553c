# Sourced by the xdotool scripts (gui_session.sh, gui_keys.sh): opens `dronesim gui` at 1024x640
# recording into $rec and writing into $out, waits for its window, and gives the helpers.
# Keys and buttons are held for a while: ImGui 1.86 misses a press and release in one frame.
# Needs: bin scene rec out; sets pid.
"$bin" gui "$scene" --size 1024x640 --max-frames 5000 --record "$rec" --out "$out" &
pid=$!
xdotool search --sync --name "dronesim" >/dev/null
sleep 1.5
hold() { xdotool mousedown "$1"; sleep 0.15; xdotool mouseup "$1"; sleep 0.3; }
key() { xdotool keydown "$1"; sleep 0.15; xdotool keyup "$1"; sleep 0.3; }
