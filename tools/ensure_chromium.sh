#!/usr/bin/env bash
# The viewer's browser test (tests/viewer/test_view.py) drives Debian's chromium through Playwright
# (Playwright's own browser download is never used). `make test` calls this first: it installs the
# package where it can (root, or sudo without a password) and says in one line what it did.
set -u
if [ -n "${MICROSWIM_CHROMIUM:-}" ] && [ -x "${MICROSWIM_CHROMIUM}" ]; then
  echo "chromium: using MICROSWIM_CHROMIUM=${MICROSWIM_CHROMIUM}"; exit 0
fi
if command -v chromium >/dev/null 2>&1; then
  echo "chromium: found $(command -v chromium)"; exit 0
fi
SUDO=""
if [ "$(id -u)" != 0 ]; then
  if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then SUDO="sudo -n"; else
    echo "chromium: not installed and no root to install it (apt-get install -y chromium); the viewer test will fail"
    exit 0
  fi
fi
if ! command -v apt-get >/dev/null 2>&1; then
  echo "chromium: not installed and no apt-get here; install a chromium and set MICROSWIM_CHROMIUM; the viewer test will fail"
  exit 0
fi
if ($SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium) >/dev/null 2>&1; then
  echo "chromium: installed Debian's chromium ($(chromium --version 2>/dev/null | head -1)) for the viewer test"
else
  echo "chromium: apt-get install chromium failed; the viewer test will fail"
fi
exit 0
