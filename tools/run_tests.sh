#!/usr/bin/env bash
# The whole test suite. Installs what is missing, builds, then runs CTest and shows the output of
# any failing test. Tests that need ../shared/ skip with a message when it is absent.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
sb_setup
cd "$SB_BUILD"
ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" --timeout 600
