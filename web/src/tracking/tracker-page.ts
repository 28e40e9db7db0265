// The tracker document (served as tracker.html beside the app, built by web/src/tracking/vite-tracker-plugin.ts).
// Its policy allows what MediaPipe's emscripten glue needs and the app's own page refuses: 'unsafe-eval' (the glue
// builds functions with `new Function`) and blob: scripts (the model files arrive as bytes). Nothing else: no
// network at all (connect-src blob: only), no frames, no forms. The app embeds it with sandbox="allow-scripts" and
// no allow-same-origin, so the page has an opaque origin: it cannot read the app's storage, cookies or DOM.
export const TRACKER_CSP = [
  "default-src 'none'",
  "script-src 'self' blob: 'unsafe-eval' 'wasm-unsafe-eval'",
  'connect-src blob: data:',
  'media-src blob:',
  'img-src blob: data:',
  'worker-src blob:',
  "style-src 'none'",
  "frame-src 'none'",
  "object-src 'none'",
  "base-uri 'none'",
  "form-action 'none'",
].join('; ');

export const TRACKER_PAGE = 'tracker.html';
export const TRACKER_SCRIPT = 'tracker-frame.js';
/** Where the @mediapipe/face_mesh files are served, relative to the app's page. */
export const FACE_MESH_DIR = 'mediapipe/';

export function trackerPageHtml(): string {
  return `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="${TRACKER_CSP}">
<title>Glissoir face tracker</title>
<script src="./${TRACKER_SCRIPT}"></script>
</head>
<body></body>
</html>
`;
}
