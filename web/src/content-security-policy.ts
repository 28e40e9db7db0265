// The built app's Content-Security-Policy, for its page (vite.config.ts) and the face tracker's document
// (tracking/tracker-page.ts): nothing beyond its own origin, no eval and no inline script. 'wasm-unsafe-eval' only
// allows compiling WebAssembly (the solver, the meshopt decoder, Face Mesh, the KTX2 transcoder); blob: is where
// GLTFLoader puts embedded images (img-src for PNG/JPEG/WebP, connect-src for the KTX2 bytes it fetches back), and
// media-src blob: is the reference video the user opens (its bytes, never a remote URL). The KTX2 transcoder's
// worker is a file of our own (worker-src 'self', no blob: worker) whose glue needs no eval
// (rig/basis-transcoder-source.ts).
export const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self'",
  "style-src 'self'",
  "img-src 'self' data: blob:",
  "connect-src 'self' data: blob:",
  "media-src 'self' blob:",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
].join('; ');
