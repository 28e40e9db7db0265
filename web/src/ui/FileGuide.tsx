import { useDisclosure } from './Disclosure';

/**
 * The first screen's word on files (issue 31 item 6): what each kind of file opens and where it leads, so a partner
 * with only a video, or a project, knows the way in. Open on the first visit, folded once the user folds it (kept
 * over a reload); every kind also opens by a drop. Short (issue 31 item 12: the side panel's length): a line or two a kind.
 */
export function FileGuide() {
  const [open, onToggle] = useDisclosure('file-guide', true);
  return (
    <details className="panel file-guide" open={open} onToggle={onToggle} data-testid="file-guide">
      <summary>What each file opens (or drop it on the page)</summary>
      <ul>
        <li>
          <b>a rig</b> (.glb, .gltf, .rig.json): the face to animate · <i>Open rig…</i>
        </li>
        <li>
          <b>a take</b> (OpenFace .csv, .trc, .c3d, MediaPipe .json): points to bind and solve · <i>Open performance…</i>
        </li>
        <li>
          <b>a face video</b> (.mp4, .mov, .webm): the take's reference, or tracked into a take · <i>Open performance…</i>
        </li>
        <li>
          <b>a project</b> or <b>bundle</b> (.glissoir.json, .zip): the work as saved · <i>Open project… / bundle…</i>
        </li>
      </ul>
    </details>
  );
}
