# Sourced by the scripts that drive a `strata view` window with xdotool inside xvfb-run
# (viewer_keys.sh, viewer_limits.sh, viewer_resize.sh): start the viewer, wait until its title says
# something, and quit it. The caller sets $strata; failures are counted in $failures. Each wait polls
# up to 60 s, and stops at once when the viewer has ended.
failures=0
pid=""
window=""

fail() { failures=$((failures + 1)); echo "FAIL: $*"; }

ended() {  # ended NAME: true (and a failure) when the viewer is no longer running
  kill -0 "$pid" 2>/dev/null && return 1
  wait "$pid"
  fail "$1: the viewer ended (exit $?)"
}

# A viewer started right after the previous one quit sometimes finds no display (exit 2, "Failed to
# open display"; about 1 run in 3 at the resize checks), likely while the X server resets after its
# last client left. Such a start is tried once more, a second later.
# The overlay is hidden (an interactive viewer would show it, over the place where the scripts drag);
# set overlay=on before a start to show it.
start_viewer() {  # start_viewer ARGS...: sets $pid and $window, once the first frame's time is in the title
  local attempt
  for attempt in 1 2; do
    "$strata" view --overlay "${overlay:-off}" "$@" &
    pid=$!
    window=""
    for _ in $(seq 600); do
      window=$(xdotool search --name "strata view: " 2>/dev/null | head -1) && [ -n "$window" ] && return 0
      if ! kill -0 "$pid" 2>/dev/null; then
        wait "$pid"
        local code=$?
        [ "$attempt" -eq 1 ] && [ "$code" -eq 2 ] && { sleep 1; continue 2; }
        fail "start: the viewer ended (exit $code)"
        return 1
      fi
      sleep 0.1
    done
    break
  done
  fail "no window with a frame time in its title"
  kill "$pid"
  return 1
}

title_has() {  # title_has NAME TEXT: wait until the window title contains TEXT
  for _ in $(seq 600); do
    case "$(xdotool getwindowname "$window" 2>/dev/null)" in *"$2"*) return 0 ;; esac
    ended "$1" && return 1
    sleep 0.1
  done
  fail "$1: title '$(xdotool getwindowname "$window")' lacks '$2'"
}

quit_viewer() {  # quit_viewer NAME: Esc ends the viewer with exit 0 (3: validation messages)
  ended "$1" && return 1
  xdotool key --window "$window" Escape 2>/dev/null  # the key-up may find the window gone
  for _ in $(seq 600); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then fail "$1: Esc did not quit"; kill "$pid"; fi
  wait "$pid"
  local code=$?
  [ "$code" -eq 0 ] || fail "$1: exit $code after Esc (3: validation messages)"
}
