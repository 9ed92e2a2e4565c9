# Sourced by the other scripts: puts the pinned web tools first on PATH.
export PATH="$PWD/web/node_modules/.bin:${CARGO_INSTALL_ROOT:-${CARGO_HOME:-$HOME/.cargo}}/bin:$PATH"
export TRUNK_SKIP_VERSION_CHECK=true
