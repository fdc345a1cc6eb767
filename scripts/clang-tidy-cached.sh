#!/usr/bin/env bash
# clang-tidy-14 on the given files, skipping each whose preprocessed source, compile flags and
# .clang-tidy passed before: a clean verdict is kept under LTSG_TIDY_CACHE (default
# ~/.cache/ltsg-clang-tidy), keyed by their SHA-256. Findings are printed and never cached.
# Usage: clang-tidy-cached.sh BUILD_DIR FILE...
set -uo pipefail
build=$1
shift
cache=${LTSG_TIDY_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/ltsg-clang-tidy}
mkdir -p "$cache"
root=$(realpath .)
config_sha=$( (cat .clang-tidy; clang-tidy-14 --version) | sha256sum | cut -c1-64)
for f in "$@"; do
  # The file's compile command without its output: preprocess it instead.
  cmd=$(/usr/bin/python3 - "$build/compile_commands.json" "$(realpath "$f")" <<'PY'
import json, shlex, sys
for e in json.load(open(sys.argv[1])):
    if e["file"] == sys.argv[2]:
        a = shlex.split(e["command"]) if "command" in e else e["arguments"]
        out, skip = [], False
        for x in a:
            if skip: skip = False; continue
            if x == "-o": skip = True; continue
            if x == "-c": continue
            out.append(x)
        print(e["directory"] + "\t" + shlex.join(out[:-1] + ["-E", "-P", out[-1]])); break
PY
)
  key=""
  if [ -n "$cmd" ]; then
    dir=${cmd%%$'\t'*}
    # Paths below the checkout are hashed relative to it, so another clone hits the cache.
    pp=$(cd "$dir" && eval "${cmd#*$'\t'}" 2>/dev/null | sed "s#$root##g" | sha256sum | cut -c1-64)
    flags=$(printf '%s' "${cmd#*$'\t'}" | sed "s#$root##g" | sha256sum | cut -c1-64)
    key=$(printf '%s %s %s' "$pp" "$flags" "$config_sha" | sha256sum | cut -c1-64)
    if [ -f "$cache/$key" ]; then continue; fi
  fi
  out=$(clang-tidy-14 -p "$build" --quiet "$f" 2>/dev/null)
  if [ -n "$out" ]; then printf '%s\n' "$out"; fi
  if [ -n "$key" ] && ! printf '%s' "$out" | grep -q "warning\|error"; then touch "$cache/$key"; fi
done
