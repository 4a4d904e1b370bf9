#!/usr/bin/env bash
# Install the Debian packages MARCER needs, only those that are missing (Debian 12, as root).
set -euo pipefail
# chromium: the browser tests' headless browser (Playwright drives it; no browser download).
# sox: the speech benchmark mixes its noise with it.
need=(python3-venv espeak-ng libportaudio2 chromium sox)
missing=()
for pkg in "${need[@]}"; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
# A Python that is not Debian's (pyenv, a container image) brings its own venv module.
if python3 -c "import venv, ensurepip" >/dev/null 2>&1; then
  missing=("${missing[@]/python3-venv}")
fi
missing=($(printf '%s\n' "${missing[@]}" | sed '/^$/d'))
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "system-deps: missing Debian packages: ${missing[*]} (run as root, or apt-get install them)" >&2
  exit 1
fi
echo "system-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
