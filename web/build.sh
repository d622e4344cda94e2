#!/usr/bin/env bash
# Builds the browser version of marsim into web/dist/ (index.html, the
# wasm module and its JavaScript glue), from Debian's packages and
# crates.io only:
#   - Debian's Rust for the web (rustc-web, cargo-web, rust-web-src and
#     lld-22, which its rust-lld points at), called by full path, so the
#     rustup toolchain stays first on PATH; std is built from source for
#     wasm32-unknown-unknown (-Z build-std, allowed by RUSTC_BOOTSTRAP);
#   - wasm-bindgen-cli from crates.io, at exactly the version of the
#     wasm-bindgen crate in Cargo.lock (installed without --locked: one of
#     its locked dependencies is not on the registry we reach).
# What is missing is installed (apt needs root); what is there is reused.
# Serve the result with: python3 -m http.server -d web/dist
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
DIST="$ROOT/web/dist"
TARGET_DIR="${MARSIM_WEB_TARGET_DIR:-$ROOT/target/wasm}"

APT_PACKAGES="rustc-web cargo-web rust-web-src lld-22"
missing=""
for p in $APT_PACKAGES; do
  dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"
done
if [ -n "$missing" ]; then
  if [ "$(id -u)" != 0 ]; then
    echo "web/build.sh: needs the Debian packages$missing: run as root, or: sudo apt-get install -y$missing" >&2
    exit 2
  fi
  echo "== apt-get install$missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq $missing >/dev/null
fi

# wasm-bindgen-cli at the version the crate is locked to.
WB_VERSION="$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/"/, "", $3); print $3; exit }' Cargo.lock)"
if [ -z "$WB_VERSION" ]; then
  echo "web/build.sh: Cargo.lock names no wasm-bindgen version" >&2
  exit 2
fi
WB="$(command -v wasm-bindgen || true)"
if [ -z "$WB" ] || [ "$("$WB" --version | awk '{print $2}')" != "$WB_VERSION" ]; then
  echo "== cargo install wasm-bindgen-cli --version $WB_VERSION (once: several minutes)"
  cargo install -q wasm-bindgen-cli --version "$WB_VERSION"
  WB="$(command -v wasm-bindgen || echo "$HOME/.cargo/bin/wasm-bindgen")"
fi

echo "== the wasm module: Debian's /usr/bin/cargo, -Z build-std, panic = abort"
RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc RUSTC_BOOTSTRAP=1 \
  CARGO_PROFILE_RELEASE_PANIC=abort CARGO_PROFILE_RELEASE_DEBUG=false \
  CARGO_TARGET_DIR="$TARGET_DIR" \
  /usr/bin/cargo build --release -p marsim-web --target wasm32-unknown-unknown \
  -Z build-std=std,panic_abort

echo "== wasm-bindgen --target web into web/dist/"
STAGE="$(mktemp -d "$ROOT/web/.dist.XXXXXX")"
trap 'rm -rf "$STAGE"' EXIT
"$WB" --target web --no-typescript --out-dir "$STAGE" \
  "$TARGET_DIR/wasm32-unknown-unknown/release/marsim-web.wasm"
cp web/index.html "$STAGE/"
rm -rf "$DIST"
mv "$STAGE" "$DIST"
chmod 755 "$DIST"
trap - EXIT
wasm="$DIST/marsim-web_bg.wasm"
echo "web/dist/: $(du -k "$wasm" | cut -f1) kB of wasm, $(gzip -9 -c "$wasm" | wc -c | awk '{printf "%d", $1 / 1024}') kB gzipped"
