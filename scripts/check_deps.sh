#!/usr/bin/env bash
# The dependency-direction check; the logic lives in `cargo xtask check-deps`.
set -euo pipefail
cd "$(dirname "$0")/.."
exec cargo xtask check-deps
