// The import's questions and their guesses, on real faces whose axes are known: facecap's 97-point track and the
// OpenFace take (both Y up, looking toward +Z once imported), written back with every other choice of up and
// forward axes, as a file of unknown axes would come; and the Facial-Sing C3D, which states none.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import type { Performance } from '../domain/performance';
import { readArrayBuffer } from '../node/read-array-buffer';
import { axisVector } from './axes';
import { METRES_PER_UNIT, SIGNED_AXES, type SignedAxis } from './import-options';
import { importPerformance } from './import-performance';
import { previewView } from './import-preview';
import { answersProblem, guessAxes, importQuestions } from './import-questions';

const RIGS = join(__dirname, '..', '..', '..', 'public', 'rigs');
const SHARED = join(__dirname, '..', '..', '..', '..', 'shared', 'data');

/** The take as a file whose up is `up` and forward `forward` would hold it (convention: Y up, +Z forward). */
function asFile(p: Performance, up: SignedAxis, forward: SignedAxis): Performance {
  const u = axisVector(up);
  const f = axisVector(forward);
  const r = [u[1] * f[2] - u[2] * f[1], u[2] * f[0] - u[0] * f[2], u[0] * f[1] - u[1] * f[0]];
  const positions = new Float32Array(p.positions.length);
  for (let i = 0; i < positions.length; i += 3) {
    const [x, y, z] = [p.positions[i], p.positions[i + 1], p.positions[i + 2]];
    for (let a = 0; a < 3; a++) positions[i + a] = x * r[a] + y * u[a] + z * f[a];
  }
  return { ...p, positions, conversion: { ...p.conversion!, axesFrom: 'unknown', sourceUp: null, sourceForward: null } };
}

describe('import questions', () => {
  for (const [name, file] of [
    ["facecap's 97-point track", 'facecap-track-97.csv'],
    ['the OpenFace take', 'openface-test.csv'],
  ] as const) {
    it(`guesses the up and forward axes of ${name} written with any axes`, () => {
      const p = importPerformance(readFileSync(join(RIGS, file), 'utf8'), file);
      let right = 0;
      let total = 0;
      const wrong: string[] = [];
      for (const up of SIGNED_AXES)
        for (const forward of SIGNED_AXES) {
          if (up[1] === forward[1]) continue;
          total++;
          const g = guessAxes(asFile(p, up, forward));
          if (g.up === up && g.forward === forward) right++;
          else wrong.push(`${up}/${forward} -> ${g.up}/${g.forward}`);
        }
      console.log(`${name}: axes guessed right for ${right} of ${total} ways of writing it${wrong.length ? ` (wrong: ${wrong.join(', ')})` : ''}`);
      expect(right).toBe(total);
    });
  }

  it('asks the axes of the Facial-Sing C3D (it states none) and nothing of a take whose file says them', () => {
    const c3d = importPerformance(readArrayBuffer(join(SHARED, 'mocap', 'Facial-Sing.c3d')), 'Facial-Sing.c3d');
    const q = importQuestions('Facial-Sing.c3d', c3d, null, {});
    expect(q?.axes).toBeDefined();
    expect(q?.units).toBeUndefined(); // the C3D states millimetres
    console.log(`Facial-Sing.c3d: guessed up ${q!.axes!.up}, forward ${q!.axes!.forward} (${q!.axes!.why})`);
    // The live preview: with the guess the crown marker is on top and the nose tip in front, the face about 25 cm
    // tall; upside down (-z up), the chin is on top.
    const upright = previewView(q!.preview!, q!.axes!.up, q!.axes!.forward, METRES_PER_UNIT[q!.importedUnits!])!;
    expect(upright.top).toMatch(/^root-/);
    expect(upright.front).toBe('section7-2');
    expect(upright.heightMetres).toBeGreaterThan(0.15);
    expect(upright.heightMetres).toBeLessThan(0.35);
    expect(previewView(q!.preview!, '-z', '+y', METRES_PER_UNIT.mm)!.top).toMatch(/^section14-/);
    expect(previewView(q!.preview!, '+y', '-y', 1)).toBeNull();
    // Answered: nothing more to ask.
    expect(importQuestions('Facial-Sing.c3d', c3d, null, { up: q!.axes!.up, forward: q!.axes!.forward })).toBeNull();
    const openface = importPerformance(readFileSync(join(RIGS, 'openface-test.csv'), 'utf8'), 'openface-test.csv');
    expect(importQuestions('openface-test.csv', openface, null, {})).toBeNull();
    // A generic CSV in metres without a unit column: the assumed metres make a face, nothing to ask.
    const facecap = importPerformance(readFileSync(join(RIGS, 'facecap-track-97.csv'), 'utf8'), 'facecap-track-97.csv');
    expect(importQuestions('facecap-track-97.csv', facecap, null, {})).toBeNull();
  });

  it('asks the rate when a generic CSV has no time column, and the unit from the face size', () => {
    const header = 'frame,a_x,a_y,a_z,b_x,b_y,b_z,c_x,c_y,c_z,d_x,d_y,d_z';
    const rows = [0, 1].map((t) => `${t},0,0,0,140,0,0,0,200,0,70,100,30`);
    const text = `${header}\n${rows.join('\n')}\n`;
    let error = '';
    try {
      importPerformance(text, 'no-time.csv');
    } catch (e) {
      error = (e as Error).message;
    }
    expect(importQuestions('no-time.csv', null, error, {})).toEqual({ file: 'no-time.csv', fps: { guess: 30 } });
    const p = importPerformance(text, 'no-time.csv', { fps: 60 });
    const q = importQuestions('no-time.csv', p, null, { fps: 60 });
    expect(q?.units?.guess).toBe('mm'); // 200 file units tall: millimetres
    expect(answersProblem({ up: '+y', forward: '-y' })).toMatch(/different axes/);
    expect(answersProblem({ fps: 0 })).toMatch(/positive/);
    expect(answersProblem({ up: '+z', forward: '-y', fps: 100 })).toBeNull();
  });
});
