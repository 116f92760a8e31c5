#!/usr/bin/env bash
# An earlier build of rocketsheet to time against (bench_baseline.py --baseline / --also):
#
#     bash benchmarks/old_build.sh REV DIR      # prints DIR/rocketsheet
#
# checks out REV into DIR/src (a git worktree) and writes DIR/rocketsheet, which runs that
# source with the packages of the current interpreter's environment. It does not use
# PYTHONPATH: an editable install of this checkout puts an import hook ahead of PYTHONPATH
# and of sys.path, so `PYTHONPATH=old python -c ...` silently runs this checkout's code.
# Here a venv of its own (no hook) lists the old source first in a .pth file, and
# `python -P` keeps the working folder off sys.path.
set -euo pipefail
rev=${1:?usage: old_build.sh REV DIR}
dir=${2:?usage: old_build.sh REV DIR}
here=$(cd "$(dirname "$0")/.." && pwd)
python=${PYTHON:-python3}
site=$("$python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
git -C "$here" worktree add -q --detach "$dir/src" "$rev"
python3 -m venv "$dir/venv"
venv_site=$("$dir/venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
printf '%s\n%s\n' "$dir/src" "$site" > "$venv_site/rocketsheet_old_build.pth"
cat > "$dir/rocketsheet" <<EOF
#!/bin/sh
exec "$dir/venv/bin/python" -P -c "from rocketsheet.cli import main; main()" "\$@"
EOF
chmod +x "$dir/rocketsheet"
found=$("$dir/venv/bin/python" -P -c 'import rocketsheet; print(rocketsheet.__file__)')
case "$found" in
    "$dir/src/"*) echo "$dir/rocketsheet" ;;
    *) echo "old_build.sh: the old build imports $found, not $dir/src" >&2; exit 1 ;;
esac
