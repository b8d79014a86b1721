#!/usr/bin/env bash
# Apply .clang-format to every C++ file of the project.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
find "$root/include" "$root/source" "$root/tests" -name '*.h' -o -name '*.cc' | xargs clang-format -i
