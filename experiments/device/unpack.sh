# Sourced by the GPU-machine scripts: unpacks each given .deb into the private root
# /tmp/strandlab-root once (a marker per package), so that a second script started while a
# first one runs never rewrites libraries that running processes have mapped.
unpack_debs() {
  local root=/tmp/strandlab-root f
  mkdir -p "$root/.unpacked"
  for f in "$@"; do
    [ -e "$root/.unpacked/$(basename "$f")" ] && continue
    dpkg -x "$f" "$root" && touch "$root/.unpacked/$(basename "$f")"
  done
}
