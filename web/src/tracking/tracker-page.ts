// The tracker document (served as tracker.html beside the app, built by web/src/tracking/vite-tracker-plugin.ts).
// It is a page of the app's own origin under the app's own policy (content-security-policy.ts: no eval, no inline
// script, nothing from another origin): Face Mesh's glue is rewritten at build time so that it builds no function
// from a string (face-mesh-glue.ts), and its files are served from `mediapipe/` beside the page, so the service
// worker serves them offline like the rest of the build. The app embeds it in an iframe (tracker-host.ts) to give
// Face Mesh its own globals and GL context, which go when the frame is removed (cancel, a stuck tracker); the CLI
// opens it as a page of its own (cli/track-command.ts).
import { CONTENT_SECURITY_POLICY } from '../content-security-policy';

export const TRACKER_PAGE = 'tracker.html';
export const TRACKER_SCRIPT = 'tracker-frame.js';
/** Where the @mediapipe/face_mesh files are served, relative to the app's page and the tracker's. */
export const FACE_MESH_DIR = 'mediapipe/';

export function trackerPageHtml(): string {
  return `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="${CONTENT_SECURITY_POLICY}">
<link rel="icon" href="data:,">
<title>Glissoir face tracker</title>
<script src="./${TRACKER_SCRIPT}"></script>
</head>
<body></body>
</html>
`;
}
