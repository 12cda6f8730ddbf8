#!/usr/bin/env bash
# Runs a command with an X display: the current one if DISPLAY is set, else a private Xvfb server
# (1280x1024x24) started for it and stopped after it. Returns the command's exit status.
# (xvfb-run itself sometimes exits 5 when its clean-up races with the X server.)
set -u
if [ -n "${DISPLAY:-}" ]; then exec "$@"; fi
for n in $(seq 90 190); do
  [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ] || break
done
Xvfb ":$n" -screen 0 1280x1024x24 -nolisten tcp >/dev/null 2>&1 &
server=$!
for _ in $(seq 1 100); do
  [ -e "/tmp/.X11-unix/X$n" ] && break
  sleep 0.05
done
DISPLAY=":$n" "$@"
status=$?
kill "$server" 2>/dev/null
wait "$server" 2>/dev/null
exit $status
