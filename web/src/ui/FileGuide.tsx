/**
 * The first screen's word on files (issue 31 item 6): what each kind of file opens and where it leads, so a partner
 * with only a video, or a project, knows the way in. Folded away once read; every kind also opens by a drop.
 */
export function FileGuide() {
  return (
    <details className="panel file-guide" open data-testid="file-guide">
      <summary>What each file opens</summary>
      <ul>
        <li>
          <b>a rig</b> (.glb, .gltf, its .rig.json): the face to animate · <i>Open rig…</i>
        </li>
        <li>
          <b>a take</b> (OpenFace or wide .csv, .trc, .c3d, MediaPipe .json): tracked points, bound to the rig, then solved · <i>Open performance…</i>
        </li>
        <li>
          <b>a face video</b> (.mp4, .mov, .webm): the take's reference beside the rig, or tracked here into a take · <i>Open performance…</i> or <i>Open video…</i>
        </li>
        <li>
          <b>a project</b> (.glissoir.json) or <b>bundle</b> (.glissoir.zip): the work as it was saved · <i>Open project… / Open bundle…</i>
        </li>
      </ul>
      <p className="muted">Or drop any of them on the page.</p>
    </details>
  );
}
