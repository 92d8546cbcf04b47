#!/usr/bin/env bash
# hand_grasp: one entry point that sets everything up on a fresh machine, then runs a job.
#
#   ./run.sh setup            create .venv (pinned wheels of ROS 2 Jazzy), fix the wheels' CMake
#                             paths, colcon build hand_grasp_msgs and hand_grasp into install/,
#                             compile the model's numba kernels into the cache
#   ./run.sh test [ARGS]      setup, then pytest on two workers, the 15 slowest tests listed at the end
#                             (ARGS go to pytest and win: -n 0 runs in one process)
#   ./run.sh demo [ARGS]      setup, then the demo (hand_grasp.cli.demo)
#   ./run.sh bench [NAME]     setup, then the benchmarks under bench/ (all, or bench/NAME.py)
#   ./run.sh mutate [ARGS]    setup, requirements-dev.txt (cosmic-ray), then mutation testing of the core
#                             packages (mutation/mutate.py; ARGS: packages or paths, --sample N, --timeout T,
#                             --also TEST)
#   ./run.sh exec CMD [ARGS]  setup, then CMD in the built environment (e.g. an installed executable)
#   ./run.sh shell            setup, then an interactive shell in the built environment (.venv's python
#                             first on PATH, after ~/.bashrc ran)
#
# Every step is idempotent: with nothing changed, setup takes a few seconds. Nothing outside the
# repository is written. The first failing step stops the script with a message naming it.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
VENV="$ROOT/.venv"
STAMPS="$VENV/.hand_grasp_stamps"        # what the environment holds: requirements, CMake paths
TREE_STAMPS="$ROOT/.venv-cache/stamps"   # what this tree built (colcon, kernels): a worktree sharing .venv has its own
PYTHON_BIN="${HAND_GRASP_PYTHON:-python3.11}"

# Keep every cache and log inside the repository (nothing outside it is written).
export PIP_CACHE_DIR="${PIP_CACHE_DIR:-$ROOT/.venv-cache/pip}"
export MPLCONFIGDIR="${MPLCONFIGDIR:-$ROOT/.venv-cache/matplotlib}"
export ROS_HOME="${ROS_HOME:-$ROOT/log/ros}"
export NUMBA_CACHE_DIR="${NUMBA_CACHE_DIR:-$ROOT/.venv-cache/numba}"

log() { printf '[run.sh] %s\n' "$*" >&2; }
fail() { printf '[run.sh] FAILED at step "%s": %s\n' "$1" "$2" >&2; exit 1; }

# Hash of the files given (paths relative to ROOT), order-stable; missing files hash as absent.
content_hash() {
  (cd "$ROOT" && for f in "$@"; do
     if [ -d "$f" ]; then find "$f" -type f ! -name '*.pyc' -print0 | sort -z | xargs -0 sha256sum
     elif [ -f "$f" ]; then sha256sum "$f"; else echo "absent $f"; fi
   done) | sha256sum | cut -d' ' -f1
}

stamp_dir() { case "$1" in colcon|kernels) echo "$TREE_STAMPS" ;; *) echo "$STAMPS" ;; esac; }
stamp_ok() { local d; d="$(stamp_dir "$1")"; [ -f "$d/$1" ] && [ "$(cat "$d/$1")" = "$2" ]; }
stamp_set() { local d; d="$(stamp_dir "$1")"; mkdir -p "$d"; printf '%s' "$2" > "$d/$1"; }

step_venv() {
  if [ -x "$VENV/bin/python" ]; then return 0; fi
  command -v "$PYTHON_BIN" >/dev/null 2>&1 || PYTHON_BIN=python3
  local ver
  ver="$("$PYTHON_BIN" -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null)" \
    || fail venv "no Python interpreter found ($PYTHON_BIN)"
  [ "$ver" = "3.11" ] || fail venv "the ROS 2 Jazzy wheels are cp311; $PYTHON_BIN is Python $ver (set HAND_GRASP_PYTHON)"
  log "creating $VENV with $PYTHON_BIN"
  "$PYTHON_BIN" -m venv "$VENV" || fail venv "python -m venv $VENV"
}

step_requirements() {
  local h; h="$(content_hash requirements.txt)"
  if stamp_ok requirements "$h"; then return 0; fi
  log "installing pinned requirements (ROS 2 Jazzy wheels, colcon, rosbags, mcap, numpy, pytest)"
  # Byte-compiled after pip, on every core (pip compiles file by file: 4 min 5 s for the step against
  # 2 min 24 s + 26 s). Not left to Python: with PYTHONDONTWRITEBYTECODE=1, as on these machines, no
  # process would write them, and each would compile its imports again (the suite took 20 min instead of 14).
  _ROS_WHEELS_BOOTSTRAP_COMPLETE=1 "$VENV/bin/python" -m pip install --disable-pip-version-check -q --no-compile \
    -r "$ROOT/requirements.txt" || fail requirements "pip install -r requirements.txt"
  "$VENV/bin/python" -m compileall -q -j 0 "$VENV/lib/python3.11/site-packages" > /dev/null \
    || fail requirements "python -m compileall (site-packages)"
  rm -f "$STAMPS/cmake_paths" "$TREE_STAMPS/colcon"
  stamp_set requirements "$h"
}

# The wheels' exported CMake targets carry include paths of the machine they were built on.
step_cmake_paths() {
  if stamp_ok cmake_paths done; then return 0; fi
  local pyinc npinc
  pyinc="$(_ROS_WHEELS_BOOTSTRAP_COMPLETE=1 "$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["include"])')" \
    || fail cmake_paths "query the interpreter's include dir"
  npinc="$(_ROS_WHEELS_BOOTSTRAP_COMPLETE=1 "$VENV/bin/python" -c 'import numpy; print(numpy.get_include())')" \
    || fail cmake_paths "query numpy's include dir"
  log "rewriting baked-in /opt/python paths in $VENV/share/*/cmake"
  { grep -rlF '/opt/python/cp311-cp311' "$VENV/share" --include='*.cmake' 2>/dev/null || true; } | while read -r f; do
    sed -i -e "s#/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include#${npinc}#g" \
           -e "s#/opt/python/cp311-cp311/include/python3.11#${pyinc}#g" "$f"
  done || fail cmake_paths "sed on the CMake export files"
  if grep -rqF '/opt/python/cp311-cp311' "$VENV/share" --include='*.cmake'; then
    fail cmake_paths "some /opt/python paths remain in $VENV/share"
  fi
  stamp_set cmake_paths done
}

ros_env() {
  export AMENT_PREFIX_PATH="$VENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
  export CMAKE_PREFIX_PATH="$VENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
  local libs="$VENV/lib" d
  for d in "$VENV"/lib/python3.11/site-packages/ros_*.libs; do libs="$libs:$d"; done
  export LD_LIBRARY_PATH="$libs${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  export _ROS_WHEELS_BOOTSTRAP_COMPLETE=1
  export PATH="$VENV/bin:$PATH"
  export VIRTUAL_ENV="$VENV"
  export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
  export MPLBACKEND="${MPLBACKEND:-Agg}"
}

step_colcon() {
  local h; h="$(content_hash msg_defs package.xml setup.py setup.cfg resource config launch requirements.txt)"
  if stamp_ok colcon "$h" && [ -f "$ROOT/install/setup.bash" ]; then return 0; fi
  log "colcon build (hand_grasp_msgs, hand_grasp)"
  mkdir -p "$ROOT/log"
  if ! (cd "$ROOT" && colcon --log-base "$ROOT/log" build --base-paths . msg_defs --symlink-install \
      --build-base "$ROOT/build" --install-base "$ROOT/install" \
      --cmake-args -DPython3_EXECUTABLE="$VENV/bin/python") > "$ROOT/log/colcon_build.out" 2>&1; then
    tail -n 40 "$ROOT/log/colcon_build.out" >&2
    fail colcon "colcon build (full output: log/colcon_build.out)"
  fi
  stamp_set colcon "$h"
}

install_env() {
  set +u
  # shellcheck disable=SC1091
  source "$ROOT/install/setup.bash" || fail env "source install/setup.bash"
  set -u
}

# Developer tools (cosmic-ray): only `mutate` needs them, so neither setup nor CI installs them.
step_dev_requirements() {
  local h; h="$(content_hash requirements-dev.txt)"
  if stamp_ok dev_requirements "$h"; then return 0; fi
  log "installing pinned developer tools (requirements-dev.txt)"
  "$VENV/bin/python" -m pip install --disable-pip-version-check -q -r "$ROOT/requirements-dev.txt" \
    || fail dev_requirements "pip install -r requirements-dev.txt"
  stamp_set dev_requirements "$h"
}

# Our own modules and the generated messages, byte-compiled in place: with PYTHONDONTWRITEBYTECODE=1
# no process writes a .pyc, and each of the suite's few hundred would compile them again (0.3 s
# each). Quick when nothing changed; an out-of-date .pyc is only ignored.
step_bytecode() {
  "$VENV/bin/python" -m compileall -q -j 0 "$ROOT/hand_grasp" "$ROOT/install" > /dev/null \
    || fail bytecode "python -m compileall hand_grasp install"
}

# The numba kernels compiled into the cache as the installed nodes import them (nodes/warmup.py's
# compile_cache, its two parts side by side): a node's first start then takes seconds instead of a minute, and the suite
# does not wait for it (its conftest only finds them cached). Once per version of the core and of the
# pinned packages: 84 s on a fresh machine, 2 s to check a warm cache.
step_kernels() {
  local h; h="$(content_hash hand_grasp/model hand_grasp/sim hand_grasp/monitor hand_grasp/physics \
                 hand_grasp/nodes/warmup.py requirements.txt)"
  if stamp_ok kernels "$h" && [ -d "$NUMBA_CACHE_DIR" ]; then return 0; fi
  log "compiling the model's kernels into the numba cache (about a minute on a fresh machine)"
  python -m hand_grasp.nodes.warmup || fail kernels "python -m hand_grasp.nodes.warmup (the model's kernels did not compile)"
  stamp_set kernels "$h"
}

setup() {
  step_venv
  step_requirements
  step_cmake_paths
  ros_env
  step_colcon
  step_bytecode
  install_env
  step_kernels
}

cmd="${1:-setup}"
[ $# -gt 0 ] && shift
case "$cmd" in
  setup) setup; log "ready: $ROOT/install" ;;
  test)
    setup
    cd "$ROOT"
    # testpaths = test (setup.cfg) when no path is given; a file's tests stay on one worker (their
    # module fixtures, e.g. one hand_sim process, are shared); docs/testing.md, "Speed"
    exec python -m pytest -n 2 --dist loadfile --durations=15 "$@" ;;
  demo)
    setup
    cd "$ROOT"
    exec python -m hand_grasp.cli.demo "$@" ;;
  bench)
    setup
    cd "$ROOT"
    if [ $# -gt 0 ]; then exec python "bench/$1.py" "${@:2}"; fi
    rc=0
    for b in bench/bench_*.py; do log "$b"; python "$b" || rc=1; done
    exit $rc ;;
  mutate)
    setup
    step_dev_requirements
    cd "$ROOT"
    exec python mutation/mutate.py "$@" ;;
  exec) setup; exec "$@" ;;
  shell)
    setup
    # ~/.bashrc runs after this script's environment (pyenv, conda, ... put their python first): an rcfile
    # that sources it, then puts .venv's bin back in front, so that python is .venv's and rclpy imports
    mkdir -p "$ROOT/log"
    rc="$ROOT/log/shell.bashrc"
    { echo '[ -f "$HOME/.bashrc" ] && . "$HOME/.bashrc"'
      printf 'export PATH=%q:"$PATH"\n' "$VENV/bin"
      echo 'PS1="(hand_grasp) ${PS1-}"'; } > "$rc"
    exec bash --rcfile "$rc" -i ;;
  *) echo "usage: ./run.sh {setup|test|demo|bench|mutate|exec|shell} [ARGS]" >&2; exit 2 ;;
esac
