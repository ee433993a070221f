#!/usr/bin/env bash
# check_lean_startup.sh BINARY... — none of the executables links OpenImageIO or anything of its
# closure (OpenCV, FFmpeg, GDAL...): softvs loads OpenImageIO through its module, only when an image
# needs it (tools/oiio_loader.hpp). Checks each one's DT_NEEDED list and every library ldd resolves.
set -euo pipefail
closure='OpenImageIO|opencv|libav(codec|format|util)|libswscale|gdal|OpenEXR|libtiff|libjpeg'
status=0
for binary in "$@"; do
    needed=$(readelf -d "$binary" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
    if grep -Ei "$closure" <<<"$needed"; then
        echo "FAIL: $binary needs the libraries above (DT_NEEDED)" >&2
        status=1
    fi
    loaded=$(ldd "$binary")
    if grep -Ei "$closure" <<<"$loaded"; then
        echo "FAIL: $binary loads the libraries above at start-up (ldd)" >&2
        status=1
    fi
    echo "$binary: $(wc -l <<<"$loaded") shared objects at start-up, none of OpenImageIO's"
done
exit $status
