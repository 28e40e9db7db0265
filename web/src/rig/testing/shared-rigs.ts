// Test helper: the real rigs from ../shared/data and public/rigs, loaded once per test file.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadRig, type LoadedRig } from '../load-rig';
import { readArrayBuffer } from '../../node/read-array-buffer';

// import.meta.url rather than __dirname: this helper also runs under plain Node ESM (tsx scripts), not only Vitest.
export const SHARED_DATA = fileURLToPath(new URL('../../../../../shared/data', import.meta.url));
export const PUBLIC_RIGS = fileURLToPath(new URL('../../../../public/rigs', import.meta.url));

export const DEMO_RIGS = {
  facecap: { file: join(SHARED_DATA, 'facecap.glb'), sidecar: null },
  rocketboxFacial: { file: join(SHARED_DATA, 'rocketbox_Female_Adult_01_facial.glb'), sidecar: null },
  rocketboxBones: {
    file: join(SHARED_DATA, 'rocketbox_Female_Adult_01.glb'),
    sidecar: join(PUBLIC_RIGS, 'rocketbox_Female_Adult_01.rig.json'),
  },
} as const;

export async function loadDemoRig(id: keyof typeof DEMO_RIGS): Promise<LoadedRig> {
  const { file, sidecar } = DEMO_RIGS[id];
  const name = file.split('/').pop()!;
  return loadRig(
    readArrayBuffer(file),
    name,
    sidecar ? { name: sidecar.split('/').pop()!, text: readFileSync(sidecar, 'utf8') } : undefined,
  );
}
