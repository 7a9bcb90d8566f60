#!/usr/bin/env bash
# No C++ function in server/, acquisition/, analysis/ or tools/ over 80 lines, first
# to last line, comments included (the dashboard's functions are held to the same by
# ESLint's max-lines-per-function, npm run lint). Universal Ctags finds where each
# function starts and ends.
#   tools/check-function-size.sh [max lines, default 80]
set -euo pipefail
cd "$(dirname "$0")/.."
max=${1:-80}
command -v ctags >/dev/null 2>&1 || tools/setup-deps.sh universal-ctags
too_long=$(ctags -x --_xformat='%{end} %{line} %F %N' --languages=C++ --kinds-c++=f --fields=+ne \
  -R server acquisition analysis tools |
  awk -v max="$max" '$1 != "" && $1 - $2 + 1 > max { printf "  %s:%s %s (%d lines)\n", $3, $2, $4, $1 - $2 + 1 }')
if [ -n "$too_long" ]; then
  echo "rotary: functions over $max lines:" >&2
  echo "$too_long" >&2
  exit 1
fi
echo "rotary: no C++ function over $max lines"
