#!/usr/bin/env bash
# Idempotent set-up for cfdemSolverVOF on Debian 12:
#  1. installs the Debian packages (OpenFOAM v1912, LIGGGHTS 3.8, libclang for bindgen,
#     Open MPI's mpirun for parallel runs),
#  2. fetches the OpenFOAM headers from the Debian *source* package of the installed version
#     into a cache outside the git tree ($CFDEM_VOF_CACHE, default ~/.cache/cfdemSolverVOF),
#  3. builds the lnInclude trees the shim compiles against.
# Re-running it does nothing that is already done.
set -euo pipefail

CACHE="${CFDEM_VOF_CACHE:-$HOME/.cache/cfdemSolverVOF}"
PKGS=(openfoam libopenfoam openfoam-examples liggghts libliggghts3 libliggghts-dev
      libclang-dev clang dpkg-dev python3 fonts-dejavu-core openmpi-bin)

log() { printf '[setup] %s\n' "$*"; }

# Rust: a cargo at least as new as the crate's rust-version (Cargo.toml).
RUST_MIN="$(sed -n 's/^rust-version *= *"\(.*\)"/\1/p' "$(dirname "$0")/../Cargo.toml" | head -n 1)"
RUST_FIX="install Rust $RUST_MIN or newer with rustup (https://rustup.rs: \`rustup toolchain install stable\`); Debian 12's cargo package is too old"
if ! command -v cargo >/dev/null 2>&1; then
    log "error: cargo not found: cfdemSolverVOF is built with Rust (Cargo.toml: rust-version $RUST_MIN)"
    log "fix: $RUST_FIX, then open a new shell (or \`. ~/.cargo/env\`)"
    exit 1
fi
RUST_HAVE="$(cargo --version | awk '{print $2}')"
if [ "$(printf '%s\n%s\n' "$RUST_MIN" "$RUST_HAVE" | sort -V | head -n 1)" != "$RUST_MIN" ]; then
    log "error: cargo $RUST_HAVE ($(command -v cargo)) is older than the crate's rust-version $RUST_MIN (Cargo.toml)"
    log "fix: $RUST_FIX (or \`rustup update stable\`)"
    exit 1
fi
SUDO=""
if [ "$(id -u)" != 0 ]; then
    if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
        log "not root and no sudo: cannot install Debian packages"; fi
fi

missing=()
for p in "${PKGS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    log "installing Debian packages: ${missing[*]}"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
else
    log "Debian packages present"
fi

# Version of the installed OpenFOAM binary package, without the binNMU suffix (+b1):
# the source package carries the upstream+debian revision only.
FOAM_DEB_VERSION="$(dpkg-query -W -f='${Version}' openfoam | sed 's/+b[0-9]*$//')"
FOAM_UPSTREAM="${FOAM_DEB_VERSION%-*}"
SRC_ROOT="$CACHE/openfoam-$FOAM_DEB_VERSION"
FOAM_SRC="$SRC_ROOT/src"
STAMP="$SRC_ROOT/.lnInclude-done"

if [ -f "$STAMP" ]; then
    log "OpenFOAM $FOAM_UPSTREAM headers ready in $SRC_ROOT"
    exit 0
fi

mkdir -p "$CACHE"
if [ ! -d "$FOAM_SRC" ]; then
    # A deb-src entry derived from the existing apt source entries (no host name written here).
    if ! apt-get source --print-uris "openfoam=$FOAM_DEB_VERSION" >/dev/null 2>&1; then
        log "adding deb-src entries derived from the existing apt sources"
        if [ -f /etc/apt/sources.list.d/debian.sources ]; then
            sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources \
                | $SUDO tee /etc/apt/sources.list.d/cfdem-deb-src.sources >/dev/null
        fi
        if [ -f /etc/apt/sources.list ] && grep -q '^deb ' /etc/apt/sources.list; then
            grep '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' \
                | $SUDO tee /etc/apt/sources.list.d/cfdem-deb-src.list >/dev/null
        fi
        $SUDO apt-get update -qq
    fi
    tmp="$(mktemp -d "$CACHE/.fetch.XXXXXX")"
    trap 'rm -rf "$tmp"' EXIT
    log "fetching the Debian source package openfoam=$FOAM_DEB_VERSION"
    (cd "$tmp" && apt-get source --download-only "openfoam=$FOAM_DEB_VERSION" >/dev/null 2>&1)
    log "unpacking (patches applied, as Debian built it)"
    (cd "$tmp" && dpkg-source -x ./*.dsc unpacked >/dev/null 2>&1)
    rm -rf "$SRC_ROOT"
    mv "$tmp/unpacked" "$SRC_ROOT"
    rm -rf "$tmp"; trap - EXIT
fi

# lnInclude: a flat folder of symlinks to every .H/.C file of a library's source tree,
# what wmakeLnInclude would make. Only the libraries the shim includes from.
LIBS=(OpenFOAM OSspecific/POSIX finiteVolume meshTools sampling dynamicFvMesh dynamicMesh
      fileFormats surfMesh fvOptions
      transportModels/incompressible transportModels/interfaceProperties
      transportModels/twoPhaseMixture transportModels/immiscibleIncompressibleTwoPhaseMixture
      TurbulenceModels/turbulenceModels TurbulenceModels/incompressible)
log "building lnInclude trees"
for lib in "${LIBS[@]}"; do
    d="$FOAM_SRC/$lib"
    [ -d "$d" ] || { log "missing source folder $d"; exit 1; }
    rm -rf "$d/lnInclude"; mkdir -p "$d/lnInclude"
    ( cd "$d" && find . -path ./lnInclude -prune -o -type f \( -name '*.H' -o -name '*.C' -o -name '*.h' \) -print \
        | while read -r f; do ln -sf "../${f#./}" "lnInclude/$(basename "$f")"; done )
done
touch "$STAMP"
log "OpenFOAM $FOAM_UPSTREAM headers ready in $SRC_ROOT"
