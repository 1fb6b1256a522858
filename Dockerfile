# MoCon Web's engine and `mocon` CLI in a container, for batch runs on a
# cluster (docs/batch.md). Debian 12 (bookworm) with Node 20; the repo's own
# scripts/setup.sh does every install (apt packages, the Debian source
# packages of MuJoCo 2.2.2 and its dependencies, checked by sha256, npm ci),
# then the wasm core is built. NOTE: written on a machine without a Docker
# engine, so this file has not been built there (see docs/batch.md).
#
#   docker build -t mocon:0.1.0 .
#   docker run --rm --user "$(id -u):$(id -g)" -v "$PWD/data:/data" mocon:0.1.0 \
#     batch /data/manifest.txt --out /data/out
FROM node:20-bookworm-slim

# No NODE_ENV=production: the CLI runs its TypeScript through tsx, a dev dependency.
ENV DEBIAN_FRONTEND=noninteractive \
    MOCON_SETUP_BROWSER=0
WORKDIR /opt/mocon

# 1. Set-up layer: only what setup.sh reads, so a code change does not redo
#    apt, the third-party sources and npm ci. No Chromium (no browser tests here).
COPY package.json package-lock.json ./
COPY scripts/ ./scripts/
RUN bash scripts/setup.sh \
 && rm -rf /var/lib/apt/lists/* /root/.npm

# 2. The sources, then the wasm core (emscripten; the native build is for tests only).
COPY . .
RUN npm run build:wasm -- wasm \
 && test -f .cache/build/wasm/mocon_core.wasm \
 && node bin/mocon.js --help >/dev/null

# Kubernetes pods run the CLI as PID 1: `mocon batch` handles SIGTERM itself
# (drops the clip in progress, writes nothing partial, exits 143).
USER node
ENTRYPOINT ["node", "/opt/mocon/bin/mocon.js"]
CMD ["--help"]
