#!/usr/bin/env bash
# Installs what frankenlab needs on a fresh Debian/Ubuntu machine, then returns.
# Safe to run again: it only installs what is missing.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

packages=(gcc binutils mesa-vulkan-drivers libvulkan1 vulkan-tools vulkan-validationlayers
  libshaderc-dev glslang-dev spirv-tools xvfb xauth xdotool
  libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon-x11-0)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if ! command -v cargo >/dev/null 2>&1; then
  echo "setup: cargo not found; install Rust 1.88 or newer with rustup (https://rustup.rs) and run this again" >&2
  exit 1
fi
for tool in fmt clippy; do
  if ! cargo "$tool" --version >/dev/null 2>&1; then
    echo "setup: adding the rustup component for cargo $tool"
    rustup component add "$([ "$tool" = fmt ] && echo rustfmt || echo clippy)"
  fi
done

# Debian's libshaderc.so lacks its glslang/SPIRV-Tools dependencies and does not link:
# merge the static archives into one libshaderc_combined.a that shaderc-sys links against
# (.cargo/config.toml points SHADERC_LIB_DIR here).
combined="$root/.shaderc/libshaderc_combined.a"
if [ ! -f "$combined" ]; then
  lib="/usr/lib/$(gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)"
  mkdir -p "$root/.shaderc"
  {
    echo "CREATE $combined.tmp"
    for a in shaderc_combined glslang MachineIndependent GenericCodeGen OSDependent OGLCompiler \
      SPIRV HLSL glslang-default-resource-limits SPIRV-Tools-opt SPIRV-Tools; do
      echo "ADDLIB $lib/lib$a.a"
    done
    echo SAVE
    echo END
  } | ar -M
  mv "$combined.tmp" "$combined"
  echo "setup: merged shaderc into $combined"
fi

# The Khronos glTF validator, for the glTF export tests, from the npm registry (into
# .tools/, pinned); skipped with a note when node and npm are not on this machine.
validator_version="2.0.0-dev.3.10"
if command -v npm >/dev/null 2>&1; then
  installed="$root/.tools/node_modules/gltf-validator/package.json"
  if ! grep -q "\"version\": \"$validator_version\"" "$installed" 2>/dev/null; then
    echo "setup: installing gltf-validator $validator_version into .tools/"
    mkdir -p "$root/.tools"
    npm install --prefix "$root/.tools" --no-audit --no-fund --no-save --silent \
      "gltf-validator@$validator_version"
  fi
else
  echo "setup: npm not found; the glTF export tests will say that the validator did not run"
fi
