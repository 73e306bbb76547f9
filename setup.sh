#!/usr/bin/env bash
# Create (or reuse) .venv/ at the repository root and install softfoam into it:
#   pip install -e ".[fenicsx,test]"   (FEniCSx 0.11 from PyPI: dolfinx-solver-real, mpich)
#
# Needs Python >= 3.12 (the dolfinx-solver-real wheel is cp312 abi3). The interpreter is
# found by itself: $SOFTFOAM_PYTHON if set, else python3.13, python3.12, python3 on PATH,
# else the newest pyenv-installed version >= 3.12. Every candidate is asked for its own
# version, so a pyenv shim that resolves to an older global Python is skipped.
#
# Idempotent: once installed, a rerun only checks the venv and exits (well under a
# second) unless pyproject.toml or this script is newer than .venv/.softfoam-installed.
# Set SOFTFOAM_FORCE_INSTALL=1 to reinstall anyway.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
VENV="$ROOT/.venv"
STAMP="$VENV/.softfoam-installed"
MIN_MAJOR=3
MIN_MINOR=12

say() { printf 'setup.sh: %s\n' "$*" >&2; }
die() { printf 'setup.sh: error: %s\n' "$*" >&2; exit 1; }

# Prints "X.Y.Z" and succeeds if "$1" runs and is a Python >= 3.12.
python_ok() {
    "$1" -c "import sys; v = sys.version_info
print('%d.%d.%d' % v[:3]); sys.exit(0 if v >= ($MIN_MAJOR, $MIN_MINOR) else 1)" 2>/dev/null
}

find_python() {
    local cand version root
    for cand in python3.13 python3.12 python3; do
        command -v "$cand" >/dev/null 2>&1 || continue
        if version=$(python_ok "$cand"); then
            say "using $(command -v "$cand") (Python $version)"
            command -v "$cand"
            return 0
        fi
    done
    # pyenv installs, newest first. Ask each interpreter its version, sort on that.
    root=""
    if command -v pyenv >/dev/null 2>&1; then
        root=$(pyenv root 2>/dev/null || true)
    fi
    [[ -n "$root" ]] || root="${PYENV_ROOT:-$HOME/.pyenv}"
    local best="" best_version="" line
    if [[ -d "$root/versions" ]]; then
        while IFS=' ' read -r version cand; do
            [[ -n "$cand" ]] || continue
            best="$cand"; best_version="$version"
            break
        done < <(
            for cand in "$root"/versions/*/bin/python; do
                [[ -x "$cand" ]] || continue
                if line=$(python_ok "$cand"); then
                    printf '%s %s\n' "$line" "$cand"
                fi
            done | sort -t. -k1,1nr -k2,2nr -k3,3nr
        )
    fi
    if [[ -n "$best" ]]; then
        say "using pyenv's $best (Python $best_version)"
        printf '%s\n' "$best"
        return 0
    fi
    return 1
}

no_python() {
    cat >&2 <<EOF
setup.sh: error: no Python >= $MIN_MAJOR.$MIN_MINOR found.
  Looked for: python3.13, python3.12, python3 on PATH, and ${PYENV_ROOT:-$HOME/.pyenv}/versions/*/bin/python.
  (FEniCSx 0.11 from PyPI, dolfinx-solver-real, needs Python >= 3.12.)
  Install one, e.g. 'pyenv install 3.12' or your system's python3.12 package (with venv),
  or point SOFTFOAM_PYTHON at it: SOFTFOAM_PYTHON=/path/to/python3.12 ./setup.sh
  Or use the Docker image instead: docker build -t softfoam .
EOF
    exit 1
}

cd "$ROOT"

# 1. The venv: reuse it if its python runs and is >= 3.12, else (re)create it.
if [[ -x "$VENV/bin/python" ]] && venv_version=$(python_ok "$VENV/bin/python"); then
    :
else
    if [[ -e "$VENV" ]]; then
        say ".venv exists but its python is missing, broken or older than $MIN_MAJOR.$MIN_MINOR; recreating it"
    fi
    if [[ -n "${SOFTFOAM_PYTHON:-}" ]]; then
        python_ok "$SOFTFOAM_PYTHON" >/dev/null \
            || die "SOFTFOAM_PYTHON=$SOFTFOAM_PYTHON is not a working Python >= $MIN_MAJOR.$MIN_MINOR"
        PY=$SOFTFOAM_PYTHON
    else
        PY=$(find_python) || no_python
    fi
    say "creating $VENV"
    "$PY" -m venv --clear "$VENV" \
        || die "'$PY -m venv' failed (on Debian/Ubuntu install the python3.X-venv package)"
    venv_version=$(python_ok "$VENV/bin/python") || die "the new venv's python does not run"
    rm -f "$STAMP"
fi

# 2. The install, skipped while the stamp is newer than what defines it.
if [[ -z "${SOFTFOAM_FORCE_INSTALL:-}" && -f "$STAMP" && "$STAMP" -nt pyproject.toml \
      && "$STAMP" -nt "$ROOT/setup.sh" && -x "$VENV/bin/softfoam" ]]; then
    exit 0
fi

say "installing softfoam into .venv (Python $venv_version): pip install -e \".[fenicsx,test]\""
export PIP_DISABLE_PIP_VERSION_CHECK=1
pip_flags=()
if [[ -n "${CI:-}" || ! -t 1 ]]; then
    pip_flags+=(--progress-bar off)
fi
start=$SECONDS
"$VENV/bin/python" -m pip install ${pip_flags[@]+"${pip_flags[@]}"} --upgrade pip \
    || die "could not upgrade pip in .venv (no network? see pip's message above)"
"$VENV/bin/python" -m pip install ${pip_flags[@]+"${pip_flags[@]}"} -e ".[fenicsx,test]" \
    || die "pip install -e \".[fenicsx,test]\" failed (see pip's message above)"
"$VENV/bin/python" -c "import dolfinx_solver, dolfinx, softfoam_app" \
    || die "the install finished but 'import dolfinx_solver, dolfinx, softfoam_app' fails"
touch "$STAMP"
say "done in $((SECONDS - start)) s; run '.venv/bin/softfoam --help' or 'make run'"
