#!/usr/bin/env bash
# paraview-check.sh: do ibdem's VTK XML frames open in the *stock* ParaView of
# Debian 12 (paraview / python3-paraview 5.11.0, built against the system
# libexpat1 with the security fix for CVE-2023-52425)?
#
# NOT FOR CI, and never run from .ci/run: the first run debootstraps a Debian 12
# root file system and installs ParaView into it (downloads about 0.5 GB: the
# base system plus 387 MB of packages; took 4.5 minutes on a 2-core machine with
# a fast mirror, allow 10-15 on a slow one; leaves 2.4 GB on disk). Later runs
# reuse the root and take about 8 s. Needs root (debootstrap, chroot, mount).
# Only reading is checked: Debian's ParaView renders through X (GLX), so
# Render()/SaveScreenshot() crash without DISPLAY even with
# --force-offscreen-rendering; reading works with pvpython, pvbatch or python3.
# ParaView is never installed on the host: it conflicts with libvtk9-dev.
#
# Usage:
#   scripts/paraview-check.sh RUN_DIR [RUN_DIR ...]  check the frames of runs
#   scripts/paraview-check.sh --setup                 only create / show the root
#   scripts/paraview-check.sh --selftest              write .vtu/.vti/.vtp files
#        with ParaView's own VTK (ascii, inline binary, appended raw / base64,
#        zlib or not; 3 and 20000 points) and read them back with the stock
#        reader (informative, exit 0: in 5.11.0 + libexpat1 2.5.0-1+deb12u5
#        every appended file over ~4 KB fails, inline binary and ascii pass)
#   scripts/paraview-check.sh --upgrade ...           apt-get upgrade the root first
# A RUN_DIR holds series.pvd and frames/. It is bind-mounted read-only into the
# root (copied if the mount fails). For every time step of series.pvd the
# PVDReader output is listed (points, cells, arrays of each block), then every
# frame file is opened directly with the matching XML reader. A frame fails if
# vtkXML*Parser / vtkXML*Reader print an error on stderr (e.g. "not
# well-formed (invalid token)") or if it has no points. Exit 0 only if no frame
# failed; the last line is "paraview-check: N frames, M failed".
#
# Environment: IBDEM_PARAVIEW_ROOT (default /var/lib/ibdem-paraview-root),
# IBDEM_PARAVIEW_MIRROR (default http://deb.debian.org/debian).
set -euo pipefail

ROOT=${IBDEM_PARAVIEW_ROOT:-/var/lib/ibdem-paraview-root}
MIRROR=${IBDEM_PARAVIEW_MIRROR:-http://deb.debian.org/debian}
SECURITY_MIRROR=${IBDEM_PARAVIEW_SECURITY_MIRROR:-http://deb.debian.org/debian-security}
READY="$ROOT/.ibdem-paraview-ready"
VERSIONS="$ROOT/ibdem-versions.txt"
# python3-paraview depends on paraview (= same version), which brings pvpython
# and pvbatch; nothing else is needed to read files offscreen without DISPLAY.
PKGS=(python3-paraview)

log() { echo "paraview-check: $*" >&2; }
die() { log "$*"; exit 2; }

setup=0 selftest=0 upgrade=0 runs=()
for a in "$@"; do
  case "$a" in
    --setup) setup=1 ;;
    --selftest) selftest=1 ;;
    --upgrade) upgrade=1 ;;
    -h|--help) sed -n '2,32p' "$0"; exit 0 ;;
    -*) die "unknown option $a" ;;
    *) runs+=("$a") ;;
  esac
done
[ $setup -eq 1 ] || [ $selftest -eq 1 ] || [ ${#runs[@]} -gt 0 ] ||
  die "usage: $0 [--setup] [--selftest] [--upgrade] RUN_DIR..."
[ "$(id -u)" -eq 0 ] || die "must run as root (debootstrap, chroot, mount)"

# ---- mounts: only while needed, always undone -------------------------------
MOUNTS=()   # mount points to undo, in reverse order
RUNDIRS=()  # folders made for the runs (mount points or copies) to delete
cleanup() {
  local i
  for ((i = ${#MOUNTS[@]} - 1; i >= 0; i--)); do
    umount "${MOUNTS[$i]}" 2>/dev/null || umount -l "${MOUNTS[$i]}" 2>/dev/null || true
  done
  MOUNTS=()
  for i in "${RUNDIRS[@]}"; do
    if mountpoint -q "$i"; then log "still mounted, left: $i"; else rm -rf --one-file-system -- "$i"; fi
  done
  RUNDIRS=()
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mount_system() {   # /proc (and /dev if debootstrap could not make its nodes)
  if ! mountpoint -q "$ROOT/proc"; then
    mount -t proc proc "$ROOT/proc"
    MOUNTS+=("$ROOT/proc")
  fi
  if [ ! -c "$ROOT/dev/null" ] && ! mountpoint -q "$ROOT/dev"; then
    mount --bind /dev "$ROOT/dev"
    MOUNTS+=("$ROOT/dev")
  fi
}

in_root() {   # run a command in the root with a clean environment (no DISPLAY)
  chroot "$ROOT" /usr/bin/env -i HOME=/root LANG=C.UTF-8 \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    DEBIAN_FRONTEND=noninteractive "$@"
}

under_root_mounted() {   # refuse to delete a root that still has mounts in it
  awk -v r="$ROOT" '$2 == r || index($2, r "/") == 1 { found = 1 } END { exit !found }' /proc/mounts
}

# ---- the root file system ------------------------------------------------------
create_root() {
  command -v debootstrap >/dev/null ||
    die "debootstrap missing: apt-get install -y --no-install-recommends debootstrap"
  local t0=$SECONDS
  if [ -e "$ROOT/debootstrap" ] || { [ -e "$ROOT" ] && [ ! -x "$ROOT/usr/bin/apt-get" ]; }; then
    under_root_mounted && die "$ROOT is half made and still has mounts; unmount them first"
    log "removing the half-made root $ROOT"
    rm -rf --one-file-system -- "$ROOT"
  fi
  if [ ! -x "$ROOT/usr/bin/apt-get" ]; then
    log "debootstrap --variant=minbase bookworm $ROOT $MIRROR"
    mkdir -p "$(dirname "$ROOT")"
    debootstrap --variant=minbase bookworm "$ROOT" "$MIRROR"
  fi
  # Same suites as the host: the point release, updates and security updates
  # (the patched libexpat1 comes from bookworm-security).
  cat >"$ROOT/etc/apt/sources.list" <<EOF
deb $MIRROR bookworm main
deb $MIRROR bookworm-updates main
deb $SECURITY_MIRROR bookworm-security main
EOF
  printf '#!/bin/sh\nexit 101\n' >"$ROOT/usr/sbin/policy-rc.d"
  chmod 755 "$ROOT/usr/sbin/policy-rc.d"
  cp -L /etc/resolv.conf "$ROOT/etc/resolv.conf"
  mount_system
  in_root apt-get update -q
  in_root apt-get -y -q upgrade
  in_root apt-get install -y -q --no-install-recommends "${PKGS[@]}"
  in_root apt-get clean
  cleanup
  touch "$READY"
  log "root ready in $((SECONDS - t0)) s"
}

upgrade_root() {
  cp -L /etc/resolv.conf "$ROOT/etc/resolv.conf"
  mount_system
  in_root apt-get update -q
  in_root apt-get -y -q upgrade
  in_root apt-get clean
  cleanup
}

record_versions() {
  in_root dpkg-query -W -f='${Package} ${Version}\n' \
    paraview python3-paraview libexpat1 python3 >"$VERSIONS"
  while read -r p v; do log "root has $p $v"; done <"$VERSIONS"
}

[ -f "$READY" ] || create_root
[ $upgrade -eq 0 ] || upgrade_root
record_versions
[ $setup -eq 0 ] || [ $selftest -eq 1 ] || [ ${#runs[@]} -gt 0 ] || exit 0

# ---- the checker, run by ParaView's python inside the root --------------------
mkdir -p "$ROOT/opt/ibdem"
cat >"$ROOT/opt/ibdem/pvcheck.py" <<'PY'
"""Open ibdem frames in stock ParaView. argv: --selftest DIR | RUN_DIR..."""
import glob, os, re, sys, tempfile
import xml.etree.ElementTree as ET

from paraview import simple
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet, vtkDataSet

READERS = {".vtu": "XMLUnstructuredGridReader", ".vti": "XMLImageDataReader",
           ".vtp": "XMLPolyDataReader"}
ERR = re.compile(r"ERR\||ERROR|Error")
SRC = re.compile(r"vtkXML\w*(Parser|Reader)")


def captured(fn):
    """Run fn() with the C++ stderr (fd 2) sent to a file; return (result, text)."""
    sys.stdout.flush(); sys.stderr.flush()
    with tempfile.TemporaryFile() as tmp:
        saved = os.dup(2)
        os.dup2(tmp.fileno(), 2)
        try:
            try:
                res = fn()
            except Exception as e:      # noqa: BLE001 - reported as a failure
                res = e
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
        tmp.seek(0)
        return res, tmp.read().decode("utf-8", "replace")


def errors_in(text):
    lines = [l.strip() for l in text.splitlines() if l.strip()]
    errs = [l for l in lines if ERR.search(l) and SRC.search(l)]
    # loguru puts the class on the same line; the old style splits
    # "ERROR: In file" / "vtkXMLDataParser (0x..): msg": keep the message line.
    return errs, lines


def arrays(ds):
    out = []
    for kind, fd in (("point", ds.GetPointData()), ("cell", ds.GetCellData()),
                     ("field", ds.GetFieldData())):
        if fd is None:
            continue
        names = [fd.GetArrayName(i) or "?" for i in range(fd.GetNumberOfArrays())]
        if names:
            out.append("%s[%s]" % (kind, ",".join(names)))
    return " ".join(out) or "no arrays"


def leaves(obj, prefix=""):
    """(name, dataset) of every leaf of a composite data set, or the data set.
    A leaf is named by the block names on its way down (ParaView's PVD
    reader names each top-level block from the DataSet's name attribute and
    puts the file's pieces under it), or by its position where unnamed."""
    if obj is None or isinstance(obj, vtkDataSet) or not obj.IsA("vtkMultiBlockDataSet"):
        yield (prefix or "(data set)", obj)
        return
    for i in range(obj.GetNumberOfBlocks()):
        md = obj.GetMetaData(i) if obj.HasMetaData(i) else None
        name = md.Get(vtkCompositeDataSet.NAME()) if md and md.Has(vtkCompositeDataSet.NAME()) else ""
        label = name or "block%d" % i
        for leaf in leaves(obj.GetBlock(i), prefix + "/" + label if prefix else label):
            yield leaf


def read_direct(path):
    """Open one file with its XML reader; return (ok, npoints, message)."""
    kind = READERS.get(os.path.splitext(path)[1])
    if kind is None:
        return False, 0, "no XML reader for this extension"
    holder = {}

    def go():
        r = getattr(simple, kind)(FileName=[path])
        holder["r"] = r
        r.UpdatePipeline()
        return r.GetClientSideObject().GetOutputDataObject(0)

    out, text = captured(go)
    errs, lines = errors_in(text)
    msg, npts, ok = "", 0, True
    if isinstance(out, Exception):
        ok, msg = False, "python exception: %r" % (out,)
    elif out is None:
        ok, msg = False, "reader gave no output"
    else:
        npts = out.GetNumberOfPoints() if hasattr(out, "GetNumberOfPoints") else 0
        ncells = out.GetNumberOfCells() if hasattr(out, "GetNumberOfCells") else 0
        msg = "%d points, %d cells, %s" % (npts, ncells, arrays(out))
        if npts <= 0:
            ok = False
    if errs:
        ok = False
        msg += " | stderr: " + " / ".join(errs[:4])
    elif lines and not ok:
        msg += " | stderr: " + " / ".join(lines[:4])
    if "r" in holder:
        simple.Delete(holder["r"])
    return ok, npts, msg


def pvd_files(pvd):
    """{file: timestep} of the DataSet entries of a .pvd (relative to it)."""
    base = os.path.dirname(pvd)
    out = {}
    for ds in ET.parse(pvd).getroot().iter("DataSet"):
        out[os.path.normpath(os.path.join(base, ds.get("file")))] = ds.get("timestep")
    return out


def check_run(run):
    pvd = os.path.join(run, "series.pvd")
    print("== run %s" % run)
    failed_steps = set()
    listed = pvd_files(pvd) if os.path.isfile(pvd) else {}
    if not os.path.isfile(pvd):
        print("  series.pvd: missing")
    else:
        holder = {}

        def make():
            holder["r"] = simple.PVDReader(FileName=pvd)
            return list(holder["r"].TimestepValues or [])
        times, text = captured(make)
        errs, _ = errors_in(text)
        if isinstance(times, Exception) or errs:
            print("  series.pvd: FAILED to open: %s" % (errs or times))
            failed_steps.add(None)
            times = []
        if not isinstance(times, list):
            times = [times]
        print("  series.pvd: %d time step(s)" % len(times))
        for t in times or [None]:
            if "r" not in holder:
                break

            def step():
                if t is None:
                    holder["r"].UpdatePipeline()
                else:
                    holder["r"].UpdatePipeline(t)
                return holder["r"].GetClientSideObject().GetOutputDataObject(0)
            out, text = captured(step)
            errs, _ = errors_in(text)
            bad = bool(errs) or isinstance(out, Exception) or out is None
            print("  t=%s:%s" % (t, " FAILED" if bad else ""))
            if out is not None and not isinstance(out, Exception):
                for name, ds in leaves(out):
                    if ds is None:
                        print("    %-12s empty block" % name)
                        bad = True
                        continue
                    n = ds.GetNumberOfPoints()
                    print("    %-12s %s %d points, %d cells, %s" % (
                        name, ds.GetClassName(), n, ds.GetNumberOfCells(), arrays(ds)))
                    bad = bad or n <= 0
            for e in errs[:4]:
                print("    stderr: %s" % e)
            if bad:
                failed_steps.add(t)
        if "r" in holder:
            simple.Delete(holder["r"])

    files = set(listed)
    for ext in READERS:
        files.update(os.path.normpath(p) for p in glob.glob(os.path.join(run, "frames", "*" + ext)))
    nfail = 0
    for f in sorted(files):
        ok, _, msg = read_direct(f)
        ts = listed.get(f)
        step_bad = None in failed_steps or (ts is not None and any(
            s is not None and abs(float(ts) - s) <= 1e-12 * max(1.0, abs(s)) for s in failed_steps))
        if ok and step_bad:
            ok, msg = False, msg + " | its PVD time step failed"
        nfail += not ok
        print("  %s %s: %s" % ("ok    " if ok else "FAILED", os.path.relpath(f, run), msg))
    print("  run: %d frames, %d failed" % (len(files), nfail))
    return len(files), nfail


def selftest(d):
    """Write grids in several modes with ParaView's own VTK writer; read back."""
    from vtkmodules.vtkCommonCore import vtkPoints, vtkDoubleArray
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid, VTK_VERTEX
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
    from vtkmodules.vtkIOCore import vtkZLibDataCompressor
    os.makedirs(d, exist_ok=True)
    cases = [("inline_binary_zlib", "binary", True, False),
             ("inline_binary_raw", "binary", False, False),
             ("ascii", "ascii", False, False),
             ("appended_raw_zlib", "appended", True, False),
             ("appended_raw", "appended", False, False),
             ("appended_base64_zlib", "appended", True, True),
             ("appended_base64", "appended", False, True)]
    files = []
    for n in (3, 20000):          # a file that fits one read, and a big one
        g = vtkUnstructuredGrid()
        pts = vtkPoints()
        a = vtkDoubleArray(); a.SetName("radius")
        for i in range(n):
            pts.InsertNextPoint(1e-3 * (i % 97), 1e-3 * ((i * 7) % 89), 1e-3 * ((i * 13) % 83))
            a.InsertNextValue(5e-4 + 1e-7 * (i % 11))
        g.SetPoints(pts)
        for i in range(n):
            g.InsertNextCell(VTK_VERTEX, 1, [i])
        g.GetPointData().AddArray(a)
        for name, mode, zlib, b64 in cases:
            path = os.path.join(d, "%s_%dpts.vtu" % (name, n))
            w = vtkXMLUnstructuredGridWriter()
            w.SetFileName(path)
            w.SetInputData(g)
            {"binary": w.SetDataModeToBinary, "ascii": w.SetDataModeToAscii,
             "appended": w.SetDataModeToAppended}[mode]()
            if zlib:
                w.SetCompressor(vtkZLibDataCompressor())
            else:
                w.SetCompressorTypeToNone()
            w.SetEncodeAppendedData(b64)
            (ok, text) = captured(w.Write)
            print("  wrote %s (%d bytes)%s" % (os.path.basename(path), os.path.getsize(path),
                                              "" if ok == 1 else " WRITE FAILED " + text.strip()))
            files.append(path)
    # image data and poly data too, big enough to pass one read of the parser
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPolyData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter, vtkXMLPolyDataWriter
    im = vtkImageData()
    im.SetDimensions(40, 40, 10)
    p = vtkDoubleArray(); p.SetName("pressure")
    for i in range(40 * 40 * 10):
        p.InsertNextValue(1e5 + (i * 2654435761 % 1000003) * 1e-3)  # not compressible
    im.GetPointData().AddArray(p)
    pd = vtkPolyData()
    pd.SetPoints(g.GetPoints())
    for obj, cls, ext in ((im, vtkXMLImageDataWriter, "vti"), (pd, vtkXMLPolyDataWriter, "vtp")):
        for mode in ("binary", "appended"):
            path = os.path.join(d, "%s_%s_zlib.%s" % ("inline_binary" if mode == "binary" else
                                                      "appended_base64", ext, ext))
            w = cls()
            w.SetFileName(path)
            w.SetInputData(obj)
            (w.SetDataModeToBinary if mode == "binary" else w.SetDataModeToAppended)()
            w.SetEncodeAppendedData(True)
            w.SetCompressor(vtkZLibDataCompressor())
            captured(w.Write)
            print("  wrote %s (%d bytes)" % (os.path.basename(path), os.path.getsize(path)))
            files.append(path)
    nfail = 0
    for f in files:
        ok, _, msg = read_direct(f)
        nfail += not ok
        print("  %s %s: %s" % ("ok    " if ok else "FAILED", os.path.basename(f), msg))
    print("  selftest: %d files, %d failed" % (len(files), nfail))
    return len(files), nfail


def main(argv):
    total = bad = 0
    if argv and argv[0] == "--selftest":
        print("== selftest in %s" % argv[1])
        selftest(argv[1])       # informative: appended files are expected to fail
        argv = argv[2:]
    for run in argv:
        n, m = check_run(run)
        total += n
        bad += m
    if argv:
        print("paraview-check: %d frames, %d failed" % (total, bad))
    return 1 if bad or (argv and total == 0) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
PY

# ---- make the runs visible inside the root -----------------------------------
inside=()
if [ $selftest -eq 1 ]; then
  rm -rf "$ROOT/tmp/ibdem-selftest"
  inside+=(--selftest /tmp/ibdem-selftest)
fi
i=0
for run in "${runs[@]}"; do
  run=$(cd "$run" && pwd) || die "no such folder: $run"
  [ -f "$run/series.pvd" ] || die "$run has no series.pvd"
  dst="$ROOT/mnt/ibdem-run-$$-$i"
  mkdir -p "$dst"
  RUNDIRS+=("$dst")
  if mount --bind "$run" "$dst" 2>/dev/null; then
    MOUNTS+=("$dst")
    mount -o remount,bind,ro "$dst" || log "could not make $dst read-only"
  else
    log "bind mount failed, copying $run"
    cp -a "$run/." "$dst/"
  fi
  inside+=("/mnt/ibdem-run-$$-$i")
  echo "== run $((i)) is $run"
  i=$((i + 1))
done

mount_system
# pvpython --force-offscreen-rendering works with no DISPLAY for reading; it
# never opens a window since nothing is rendered.
set +e
in_root pvpython --force-offscreen-rendering /opt/ibdem/pvcheck.py "${inside[@]}"
rc=$?
set -e
exit $rc
