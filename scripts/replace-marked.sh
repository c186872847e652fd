# Sourced by the scripts that write generated tables into Markdown files.
# replace_marked FILE BEGIN END TEXT: replaces the lines between the marker lines BEGIN and END of
# FILE (both kept) by TEXT; fails naming FILE when a marker is missing.
replace_marked() {
  local file="$1" begin="$2" end="$3" text="$4"
  grep -qF "$begin" "$file" && grep -qF "$end" "$file" || { echo "markers missing in $file" >&2; return 1; }
  {
    sed -n "1,/^${begin//\//\\/}\$/p" "$file"
    printf '%s\n' "$text"
    sed -n "/^${end//\//\\/}\$/,\$p" "$file"
  } > "$file.tmp"
  mv "$file.tmp" "$file"
}
