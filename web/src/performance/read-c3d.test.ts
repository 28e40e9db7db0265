import { describe, expect, it } from 'vitest';
import { dropoutStatistics } from './dropout-statistics';
import { importPerformance } from './import-performance';
import { C3dNumbers } from './c3d-numbers';
import { type C3dParameters, readC3dParameters } from './c3d-parameters';
import { readC3d } from './read-c3d';
import { readShared } from './test-data';

const read = (name: string, keepInvalid = false) => readC3d(readShared(`mocap/${name}`), name, { keepInvalid });
const missingOf = (p: ReturnType<typeof importPerformance>, name: string) =>
  dropoutStatistics(p).perPoint.find((s) => s.name === name)!.missing;

describe('C3D reader on the real files of SOURCES.md', () => {
  it('Facial-Sing.c3d: 38 markers, 3000 frames at 100 Hz, POINT the only group, LABELS without a description byte', () => {
    const r = read('Facial-Sing.c3d');
    expect(r.c3d).toMatchObject({ processor: 'intel', storage: 'float', firstFrame: 1, lastFrame: 3000, invalidSamples: 3716 });
    expect(r.c3d.groups).toEqual(['POINT']);
    expect(r.fps).toBe(100);
    expect(r.units).toBe('mm');
    expect(r.pointNames.slice(0, 7)).toEqual(['root-1', 'root-2', 'root-3', 'root-4', 'root-5', 'root-6', 'section1-1']);
    expect(r.pointNames[37]).toBe('Unlabeled1');
    expect(r.pointNames.filter((n) => n.startsWith('section'))).toHaveLength(31);
    // No residuals: 0.0 in every valid sample.
    expect(r.c3d.residuals.every((v) => Number.isNaN(v) || v === 0)).toBe(true);
    // Z up and the face toward -Y: converted with explicit options, since the file has no X_SCREEN/Y_SCREEN.
    expect(r.up).toBeNull();
    const p = importPerformance(readShared('mocap/Facial-Sing.c3d'), 'Facial-Sing.c3d', { up: '+z', forward: '-y' });
    expect(p.conversion).toMatchObject({ sourceUp: '+z', sourceForward: '-y', axesFrom: 'option', sourceUnits: 'mm' });
    const gaps = { 'section3-1': 33, 'section4-1': 42, 'section4-2': 110, 'section5-1': 254, 'section6-1': 257, 'section13-2': 55 };
    for (const [name, missing] of Object.entries(gaps)) expect(missingOf(p, name)).toBe(missing);
    expect(missingOf(p, 'Unlabeled1')).toBe(3000 - 35);
    // After conversion the chin is below the brows on +Y and the nose tip (section7-2) is the most forward (+Z).
    const K = 38;
    const frame = [...Array(3000).keys()].find((t) => p.pointNames.every((_, k) => k === 37 || !Number.isNaN(p.positions[(t * K + k) * 3])))!;
    const face = p.pointNames.map((n, k) => ({ n, k })).filter(({ n }) => n.startsWith('section'));
    const z = (k: number) => p.positions[(frame * K + k) * 3 + 2];
    const mostForward = face.reduce((a, b) => (z(b.k) > z(a.k) ? b : a));
    expect(mostForward.n).toBe('section7-2');
    const ys = face.map(({ k }) => p.positions[(frame * K + k) * 3 + 1]);
    expect(Math.max(...ys) - Math.min(...ys)).toBeGreaterThan(0.12); // chin (888 mm) to brows (1036 mm)
    expect(Math.max(...ys) - Math.min(...ys)).toBeLessThan(0.17);
  });

  it('Eb015pi / Eb015vr / Eb015si (Intel integer, DEC float, MIPS integer) decode to the same data', () => {
    const pi = read('Eb015pi.c3d');
    const vr = read('Eb015vr.c3d');
    const si = read('Eb015si.c3d');
    expect([pi.c3d.processor, vr.c3d.processor, si.c3d.processor]).toEqual(['intel', 'dec', 'mips']);
    expect([pi.c3d.storage, vr.c3d.storage, si.c3d.storage]).toEqual(['integer', 'float', 'integer']);
    for (const r of [pi, vr, si]) {
      expect(r.pointNames).toHaveLength(26); // POINT:LABELS has 48 entries; only POINT:USED count
      expect(r.pointNames[25]).toBe('pv4');
      expect(r.frameNumbers).toHaveLength(450);
      expect(r.fps).toBeCloseTo(50, 5);
      expect(r.units).toBe('mm');
      expect(r.c3d.invalidSamples).toBe(226);
      expect(r.c3d.analogPerFrame).toBe(64); // 16 channels x 4 samples, skipped but honoured
      expect([r.up, r.forward]).toEqual(['+z', '+x']); // X_SCREEN +Y, Y_SCREEN +Z: the viewer looks along -X
    }
    const measured = Array.from(pi.c3d.residuals).filter((v) => v > 0).sort((a, b) => a - b);
    expect(measured).toHaveLength(11455);
    expect(measured[measured.length - 1]).toBeCloseTo(6.75, 4);
    expect(measured[Math.floor(measured.length / 2)]).toBeCloseTo(0.83, 1);
    expect(Array.from(pi.c3d.residuals).filter((v) => v === 0)).toHaveLength(19);
    let worst = 0;
    for (let i = 0; i < pi.positions.length; i++) {
      for (const other of [vr, si]) {
        const a = pi.positions[i];
        const b = other.positions[i];
        expect(Number.isNaN(a)).toBe(Number.isNaN(b));
        if (!Number.isNaN(a)) worst = Math.max(worst, Math.abs(a - b));
      }
    }
    expect(worst).toBeLessThan(1e-4); // SOURCES.md: within 1e-4 mm; as float32 they agree exactly
    expect(worst).toBe(0);
    expect(Array.from(vr.c3d.cameraMasks)).toEqual(Array.from(pi.c3d.cameraMasks));
    expect(Array.from(si.c3d.residuals)).toEqual(Array.from(pi.c3d.residuals));
  });

  it('basketball.c3d: every sample flagged invalid, no POINT:UNITS, Latin-1 descriptions', () => {
    const r = read('basketball.c3d');
    expect(r.frameNumbers).toHaveLength(34);
    expect(r.pointNames).toHaveLength(22);
    expect(r.pointNames[0]).toBe('2000');
    expect(r.fps!).toBeCloseTo(25.0000019, 5);
    expect(r.c3d.invalidSamples).toBe(748);
    expect(r.units).toBeNull();
    expect(r.c3d.descriptions).toContain('re. Hüfte');
    expect(r.c3d.descriptions).toContain('li. Fußspitze');
    expect(r.warnings.join(' ')).toMatch(/no valid samples: all 748 residual words are negative/);
    expect(r.warnings.join(' ')).toMatch(/POINT:UNITS is missing/);
    expect(r.positions.every(Number.isNaN)).toBe(true);
    // Asked to ignore the flag, with units given: real coordinates in metres.
    const p = importPerformance(readShared('mocap/basketball.c3d'), 'basketball.c3d', { keepInvalidC3d: true, units: 'm' });
    const xs = Array.from(p.positions).filter((_, i) => i % 3 === 0);
    expect(Math.min(...xs)).toBeCloseTo(-0.6, 1);
    expect(Math.max(...xs)).toBeCloseTo(1.16, 1);
  });

  it('walking5.c3d: 40 points, 1103 frames at 250 Hz, 20,082 invalid samples, frames 1–57 empty', () => {
    const p = importPerformance(readShared('mocap/walking5.c3d'), 'walking5.c3d');
    expect(p.frameCount).toBe(1103);
    expect(p.pointNames).toHaveLength(40);
    expect(p.fps).toBe(250);
    expect(p.conversion!.sourceUnits).toBe('mm');
    const stats = dropoutStatistics(p);
    expect(stats.missingSamples).toBe(20082);
    expect(stats.completeFrames).toBe(450);
    expect(stats.emptyFrames).toBeGreaterThanOrEqual(57);
    for (let t = 0; t < 57; t++) for (let k = 0; k < 40; k++) expect(Number.isNaN(p.positions[(t * 40 + k) * 3])).toBe(true);
    expect(p.pointNames.slice(-6)).toEqual(['LAJC', 'LHJC', 'LKJC', 'RAJC', 'RHJC', 'RKJC']);
    expect(p.conversion).toMatchObject({ sourceUp: '+z', sourceForward: '-y', axesFrom: 'file' });
  });

  it('markers_analogs.c3d: 51 Subject:Marker labels, 580 frames, 760 analog values a frame skipped', () => {
    const r = read('markers_analogs.c3d');
    expect(r.pointNames).toHaveLength(51);
    expect(r.pointNames[0]).toBe('boite:gauche_ext');
    expect(r.pointNames[8]).toBe('Daphnee:ASISr');
    expect(r.frameNumbers).toHaveLength(580);
    expect(r.fps).toBe(100);
    expect(r.units).toBe('mm');
    expect(r.c3d.analogPerFrame).toBe(760);
    expect(r.c3d.invalidSamples).toBe(305);
    const p = importPerformance(readShared('mocap/markers_analogs.c3d'), 'markers_analogs.c3d');
    const stats = dropoutStatistics(p).perPoint.filter((s) => s.missing > 0);
    expect(stats).toHaveLength(13);
    expect(stats.reduce((a, b) => (b.missing > a.missing ? b : a))).toMatchObject({ name: 'Daphnee:SCAP_CP', missing: 92 });
    const stripped = importPerformance(readShared('mocap/markers_analogs.c3d'), 'markers_analogs.c3d', { stripSubjectPrefix: true });
    expect(stripped.pointNames.slice(7, 10)).toEqual(['arriere_gauche', 'ASISr', 'ASISl']);
  });
});

describe('C3D errors', () => {
  const facial = new Uint8Array(readShared('mocap/Facial-Sing.c3d'));

  it('names the frame where a truncated file is cut off', () => {
    // 38 points x 4 floats = 608 bytes a frame; keep 10.5 frames of data.
    const dataStart = (facial[16] | (facial[17] << 8)) * 512 - 512;
    const cut = facial.slice(0, dataStart + 608 * 10 + 300).buffer;
    expect(() => importPerformance(cut, 'cut.c3d')).toThrow(
      'cut.c3d: frame 11: the file is cut off: it holds 10 of the 3000 frames the header announces (1–3000); frame 11 is incomplete or missing',
    );
  });

  it('refuses a file that is not a C3D, and a header with zero frames', () => {
    expect(() => importPerformance(new TextEncoder().encode('x'.repeat(600)).buffer, 'notes.c3d')).toThrow(
      'notes.c3d: not a C3D file: byte 2 is 0x78, expected 0x50',
    );
    expect(() => importPerformance(new Uint8Array(100).buffer, 'short.c3d')).toThrow(
      'short.c3d: 100 bytes is shorter than a C3D header (512 bytes)',
    );
    const zero = facial.slice();
    zero[8] = 0; // last frame 0 < first frame 1
    zero[9] = 0;
    expect(() => importPerformance(zero.buffer, 'zero.c3d')).toThrow("zero.c3d: no frames: the header's frame range is 1–0");
    const badProcessor = facial.slice();
    badProcessor[512 + 3] = 99;
    expect(() => importPerformance(badProcessor.buffer, 'p.c3d')).toThrow(
      'p.c3d: unknown processor type 99 (expected 84 Intel, 85 DEC or 86 MIPS)',
    );
  });
});

describe('C3D detection', () => {
  it('finds a C3D by its content whatever its name, and a CSV starting with "XP" is not one', () => {
    const p = importPerformance(readShared('mocap/Eb015si.c3d'), 'download.bin');
    expect(p.conversion!.format).toBe('c3d');
    const csv = `XP,a_x,a_y,a_z\n${'1,2,3,4\n'.repeat(200)}`;
    expect(() => importPerformance(new TextEncoder().encode(csv).buffer, 'x.csv')).toThrow(
      'x.csv: line 1, column 1: the first column must be "frame" or "time", found "XP"',
    );
  });
});

// Found by the readers' fuzz test (testing/readers.fuzz.test.ts): a damaged float file.
describe('fuzz findings: C3D floats that are not finite', () => {
  /** Facial-Sing.c3d (Intel floats) with `edit` applied to its bytes, given the file's parameters. */
  const damaged = (edit: (view: DataView, parameters: C3dParameters) => void) => {
    const bytes = new Uint8Array(readShared('mocap/Facial-Sing.c3d'));
    const start = (bytes[0] - 1) * 512;
    const parameters = readC3dParameters(new C3dNumbers(bytes, 'intel'), start + 4, start + bytes[start + 2] * 512);
    edit(new DataView(bytes.buffer), parameters);
    return bytes.buffer;
  };

  it('a NaN coordinate makes its sample missing, with a warning (it was passed on as x = NaN beside a real y and z)', () => {
    const data = damaged((view, parameters) => {
      const dataStart = (parameters.number('POINT:DATA_START')! - 1) * 512;
      view.setFloat32(dataStart, Number.NaN, true); // frame 1, root-1, X
    });
    const r = readC3d(data, 'nan.c3d', { keepInvalid: false });
    expect([0, 1, 2].map((a) => r.positions[a])).toEqual([NaN, NaN, NaN]);
    expect(r.warnings).toContain('1 samples have a coordinate that is not a finite number: treated as missing');
  });

  it('an infinite POINT:RATE is no rate (it gave fps Infinity and times of NaN)', () => {
    const data = damaged((view, parameters) => view.setFloat32(parameters.get('POINT:RATE')!.dataOffset, Infinity, true));
    const r = readC3d(data, 'rate.c3d', { keepInvalid: false });
    expect(r.fps).toBeNull();
    expect(r.times).toBeNull();
    expect(r.warnings).toContain('POINT:RATE Infinity is not a usable frame rate: give fps');
  });
});
