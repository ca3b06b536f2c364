#!/usr/bin/env bash
# Makes the granflow Python package importable with no PYTHONPATH: writes a granflow.pth, naming
# python/ (the package) and BUILD/python (the compiled _granflow), into the site-packages of
# Debian's /usr/bin/python3 (the one whose NumPy and pandas the package uses), and, when the
# `python3` on PATH is another interpreter of the same version (pyenv, say), into its too, with
# Debian's dist-packages after its own so that it finds NumPy and pandas. Idempotent; setup.sh
# runs it.   usage: scripts/install-python.sh [BUILD_DIR]   (default build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
if ! ls "$build"/python/_granflow*.so >/dev/null 2>&1; then
  echo "install-python: $build/python/_granflow*.so is missing: build first (cmake --build $build)" >&2
  exit 1
fi
debian=/usr/bin/python3
version() { "$1" -c 'import sys; print("%d.%d" % sys.version_info[:2])'; }
site_dir() {  # the interpreter's site-packages where we may write: the system one as root
  if [ "$(id -u)" -eq 0 ]; then
    "$1" -c 'import sysconfig; print(sysconfig.get_path("purelib", "posix_local" if "posix_local" in sysconfig.get_scheme_names() else "posix_prefix"))'
  else
    "$1" -m site --user-site
  fi
}
write_pth() {  # interpreter, extra lines
  local dir; dir=$(site_dir "$1")
  mkdir -p "$dir"
  printf '%s\n%s\n%s' "$root/python" "$build/python" "${2:-}" > "$dir/granflow.pth"
  echo "install-python: $1 ($(version "$1")) imports granflow via $dir/granflow.pth"
}
write_pth "$debian"
on_path=$(command -v python3 || true)
if [ -n "$on_path" ] && [ "$("$on_path" -c 'import sys; print(sys.executable)')" != "$debian" ] &&
   [ "$(readlink -f "$("$on_path" -c 'import sys; print(sys.executable)')")" != "$(readlink -f $debian)" ]; then
  if [ "$(version "$on_path")" = "$(version $debian)" ]; then
    write_pth "$on_path" "$("$debian" -c 'import site; print("\n".join(p for p in site.getsitepackages() if "dist-packages" in p))')"
  else
    echo "install-python: python3 on PATH ($on_path) is $(version "$on_path"), not $(version $debian): use $debian" >&2
  fi
fi
"$debian" -c 'import granflow; print("install-python: granflow", granflow.__file__)'
