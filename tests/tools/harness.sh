# Sourced by the tools tests: strict mode, the project root, the arbor
# binary ctest names, a scratch folder removed at exit, and fail.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[1]}")/../.." && pwd)
arbor=${ARBOR:?ARBOR names the arbor binary}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
