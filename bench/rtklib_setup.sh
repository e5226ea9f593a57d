# Sourced (not run) by the bench scripts that compare plnav with RTKLIB's rnx2rtkp
# (ls_vs_rtklib.sh, rtk_vs_rtklib.sh, walk_spp_vs_rtklib.sh): the shared preamble.
#
#   here=...; source "$here/rtklib_setup.sh"
#   rtklib_setup PLNAV_BINARY DATA_SET FILE_THAT_MUST_EXIST
#
# Sets plnav (absolute path of the binary, default build/plnav), data
# (${PLNAV_DATA_DIR:-tests/data}/DATA_SET), tmp (a temporary folder removed on exit); exits 1
# with a message when the binary, rnx2rtkp or the data file is missing.
rtklib_setup() {
  plnav="$(realpath -m "${1:-$here/../build/plnav}")"
  data="${PLNAV_DATA_DIR:-$here/../tests/data}/$2"
  [[ -x "$plnav" ]] || { echo "no plnav binary at $plnav (build it first)" >&2; exit 1; }
  command -v rnx2rtkp >/dev/null || { echo "rnx2rtkp not found (Debian package rtklib)" >&2; exit 1; }
  [[ -f "$data/$3" ]] || { echo "data set absent: $data" >&2; exit 1; }
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' EXIT
}

# The MatRTKLIB base position, base_position.txt (lat lon h): sets blat, blon, bh.
rtklib_base_llh() {
  read -r blat blon bh < "$data/base_position.txt" || true  # no final newline
}
