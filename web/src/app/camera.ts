// Opening a camera for live mode (getUserMedia), with what went wrong said plainly: a refused permission, no camera,
// a camera another program holds, a page without camera access. Browser only.

export class CameraError extends Error {
  constructor(readonly reason: 'refused' | 'none' | 'busy' | 'unavailable', message: string) {
    super(message);
  }
}

/** The browser's error as the user's problem and what to do about it. */
export function cameraError(error: unknown): CameraError {
  const name = (error as { name?: string } | null)?.name ?? '';
  const detail = error instanceof Error && error.message ? ` (${error.message})` : '';
  if (name === 'NotAllowedError' || name === 'SecurityError' || name === 'PermissionDeniedError')
    return new CameraError('refused', `Camera permission was refused${detail}: allow the camera for this page in the browser's site settings, then start live mode again.`);
  if (name === 'NotFoundError' || name === 'OverconstrainedError' || name === 'DevicesNotFoundError')
    return new CameraError('none', `No camera found${detail}: connect one (or pick another in the list), then start live mode again.`);
  if (name === 'NotReadableError' || name === 'TrackStartError' || name === 'AbortError')
    return new CameraError('busy', `The camera could not be started${detail}: another program (a video call?) may be using it; close it, then start live mode again.`);
  return new CameraError('unavailable', `The camera could not be opened${detail || `: ${String(error)}`}.`);
}

export async function openCamera(deviceId: string | null): Promise<MediaStream> {
  if (!navigator.mediaDevices?.getUserMedia)
    throw new CameraError('unavailable', 'This page has no camera access: the browser allows cameras only over HTTPS or on localhost.');
  try {
    return await navigator.mediaDevices.getUserMedia({
      audio: false,
      video: deviceId ? { deviceId: { exact: deviceId }, width: { ideal: 640 }, height: { ideal: 480 } } : { width: { ideal: 640 }, height: { ideal: 480 } },
    });
  } catch (error) {
    throw cameraError(error);
  }
}

/** The cameras the browser lists (their names once a permission was given). */
export async function listCameras(): Promise<{ deviceId: string; label: string }[]> {
  if (!navigator.mediaDevices?.enumerateDevices) return [];
  const devices = await navigator.mediaDevices.enumerateDevices();
  return devices.filter((d) => d.kind === 'videoinput').map((d, i) => ({ deviceId: d.deviceId, label: d.label || `camera ${i + 1}` }));
}
