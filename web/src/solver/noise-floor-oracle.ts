// Estimators that are handed the truth (docs/solver.md "The temporal model", the floor): on a take posed on the
// rig's own face, with the true head pose, each frame is a linear measurement of the sliders, and a Gaussian model
// of how the sliders move — fitted to the TRUE curves — gives the best any smoother of this kind can do. The
// question they answer: how low can the weight MAE of a noisy take go, and which sliders hold it up.
//
// Per frame t the points read back in the rig's frame (true pose) are y_t = n + B s_t + e_t, e_t ~ N(0, sigma_t^2 I)
// on the tracked points (B: each slider's full move at the points; linear for a blendshape rig). The small pose
// error a solve must also estimate is eliminated (its 7 linearised directions, translation, rotation and scale, at
// the true shape projected out of the frame's data), so a frame's information is H_t = B^T P_t B / sigma_t^2 and its
// data c_t = B^T P_t (y_t - n) / sigma_t^2, as FastSolver's H_t with the head pose eliminated (temporal.h T6).
//
// The take's model in deviations d_t = s_t - m:
//   E = sum_t (1/2 d_t^T H_t d_t - (c_t - H_t m)^T d_t) + 1/2 d_0^T P0^-1 d_0
//       + 1/2 sum_{t>=1} (d_t - A d_{t-1})^T Q^-1 (d_t - A d_{t-1}),
// whose minimiser is the Kalman / Rauch-Tung-Striebel smoother's mean and whose inverse Hessian's diagonal blocks
// are the smoother's posterior covariances (the Hessian is block tridiagonal: solved and inverted block by block).
// With the sliders' box added (lo <= s <= hi) the minimiser is the bounded MAP, solved by ADMM (Boyd et al. 2011,
// the box's projection as the z-step, the block-tridiagonal solve as the x-step).

/** Row-major n x n. */
type Mat = Float64Array;

function matMul(a: Mat, b: Mat, n: number, transA = false, transB = false): Mat {
  const out = new Float64Array(n * n);
  for (let i = 0; i < n; i++)
    for (let k = 0; k < n; k++) {
      const aik = transA ? a[k * n + i] : a[i * n + k];
      if (aik === 0) continue;
      for (let j = 0; j < n; j++) out[i * n + j] += aik * (transB ? b[j * n + k] : b[k * n + j]);
    }
  return out;
}

function matVec(a: Mat, x: ArrayLike<number>, n: number, trans = false): Float64Array {
  const out = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    let s = 0;
    for (let k = 0; k < n; k++) s += (trans ? a[k * n + i] : a[i * n + k]) * x[k];
    out[i] = s;
  }
  return out;
}

/** Inverse of a symmetric positive definite matrix (Cholesky). */
export function spdInverse(a: Mat, n: number): Mat {
  const l = new Float64Array(n * n);
  for (let j = 0; j < n; j++) {
    let d = a[j * n + j];
    for (let k = 0; k < j; k++) d -= l[j * n + k] ** 2;
    if (!(d > 0)) throw new Error(`spdInverse: not positive definite at ${j} (${d})`);
    const ljj = Math.sqrt(d);
    l[j * n + j] = ljj;
    for (let i = j + 1; i < n; i++) {
      let s = a[i * n + j];
      for (let k = 0; k < j; k++) s -= l[i * n + k] * l[j * n + k];
      l[i * n + j] = s / ljj;
    }
  }
  // L^-1, then (L^-1)^T L^-1.
  const li = new Float64Array(n * n);
  for (let j = 0; j < n; j++) {
    li[j * n + j] = 1 / l[j * n + j];
    for (let i = j + 1; i < n; i++) {
      let s = 0;
      for (let k = j; k < i; k++) s -= l[i * n + k] * li[k * n + j];
      li[i * n + j] = s / l[i * n + i];
    }
  }
  const out = matMul(li, li, n, true, false);
  for (let i = 0; i < n; i++) for (let j = 0; j < i; j++) out[i * n + j] = out[j * n + i] = 0.5 * (out[i * n + j] + out[j * n + i]);
  return out;
}

/** Symmetric eigen-decomposition (cyclic Jacobi): values ascending, vectors column k at [i n + k]. */
export function symmetricEigen(a: Mat, n: number): { values: Float64Array; vectors: Mat } {
  const m = Float64Array.from(a);
  const v = new Float64Array(n * n);
  for (let i = 0; i < n; i++) v[i * n + i] = 1;
  for (let sweep = 0; sweep < 100; sweep++) {
    let off = 0, diag = 0;
    for (let i = 0; i < n; i++) {
      diag += m[i * n + i] ** 2;
      for (let j = i + 1; j < n; j++) off += m[i * n + j] ** 2;
    }
    if (off <= 1e-30 * diag) break;
    for (let p = 0; p < n; p++)
      for (let q = p + 1; q < n; q++) {
        const apq = m[p * n + q];
        if (Math.abs(apq) < 1e-300) continue;
        const theta = (m[q * n + q] - m[p * n + p]) / (2 * apq);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1), s = t * c;
        for (let k = 0; k < n; k++) {
          const mkp = m[k * n + p], mkq = m[k * n + q];
          m[k * n + p] = c * mkp - s * mkq;
          m[k * n + q] = s * mkp + c * mkq;
        }
        for (let k = 0; k < n; k++) {
          const mpk = m[p * n + k], mqk = m[q * n + k];
          m[p * n + k] = c * mpk - s * mqk;
          m[q * n + k] = s * mpk + c * mqk;
        }
        for (let k = 0; k < n; k++) {
          const vkp = v[k * n + p], vkq = v[k * n + q];
          v[k * n + p] = c * vkp - s * vkq;
          v[k * n + q] = s * vkp + c * vkq;
        }
      }
  }
  const order = Array.from({ length: n }, (_, i) => i).sort((x, y) => m[x * n + x] - m[y * n + y]);
  const values = Float64Array.from(order, (i) => m[i * n + i]);
  const vectors = new Float64Array(n * n);
  order.forEach((src, k) => {
    for (let i = 0; i < n; i++) vectors[i * n + k] = v[i * n + src];
  });
  return { values, vectors };
}

/** A take as linear measurements of its sliders (the module's header). */
export interface LinearTake {
  n: number;
  p: number;
  /** Per frame: H_t (n x n) and c_t (n). */
  info: Mat[];
  data: Float64Array[];
  lo: Float64Array;
  hi: Float64Array;
}

/**
 * The take read with its true pose and noise: positions frame-major 3K x P in the track (NaN = missing), poses per
 * frame, the rig's neutral (3K) and B (3K x N, column j at [r N + j]), the noise per coordinate in the track.
 */
export function linearTake(
  positions: Float32Array,
  poses: { scale: number; rotation: ArrayLike<number>; translation: ArrayLike<number> }[],
  neutral: Float64Array,
  b: Float64Array,
  truth: Float64Array,
  noise: number,
  lo: Float64Array,
  hi: Float64Array,
): LinearTake {
  const k = neutral.length / 3, n = lo.length, p = poses.length;
  const info: Mat[] = [], data: Float64Array[] = [];
  for (let t = 0; t < p; t++) {
    const { scale, rotation: r, translation: tr } = poses[t];
    const rows: number[] = [];
    const y: number[] = [];
    const shape: number[] = [];
    for (let i = 0; i < k; i++) {
      const q = [0, 1, 2].map((a) => positions[3 * (t * k + i) + a] - tr[a]);
      if (q.some((v) => !Number.isFinite(v))) continue;
      // x = R^T (q) / s
      for (let a = 0; a < 3; a++) {
        rows.push(3 * i + a);
        y.push((r[3 * a] * q[0] + r[3 * a + 1] * q[1] + r[3 * a + 2] * q[2]) / scale - neutral[3 * i + a]);
      }
      for (let a = 0; a < 3; a++) {
        let s = neutral[3 * i + a];
        for (let j = 0; j < n; j++) s += b[(3 * i + a) * n + j] * truth[t * n + j];
        shape.push(s);
      }
    }
    const m = rows.length;
    // The pose's 7 linearised directions at the true shape: translation, rotation (omega x x), scale (x).
    const g = new Float64Array(m * 7);
    for (let r3 = 0; r3 < m / 3; r3++) {
      const x = shape.slice(3 * r3, 3 * r3 + 3);
      for (let a = 0; a < 3; a++) g[(3 * r3 + a) * 7 + a] = 1;
      // e_0 x x = (0, -x2, x1), e_1 x x = (x2, 0, -x0), e_2 x x = (-x1, x0, 0)
      g[(3 * r3 + 1) * 7 + 3] = -x[2];
      g[(3 * r3 + 2) * 7 + 3] = x[1];
      g[(3 * r3 + 0) * 7 + 4] = x[2];
      g[(3 * r3 + 2) * 7 + 4] = -x[0];
      g[(3 * r3 + 0) * 7 + 5] = -x[1];
      g[(3 * r3 + 1) * 7 + 5] = x[0];
      for (let a = 0; a < 3; a++) g[(3 * r3 + a) * 7 + 6] = x[a];
    }
    // P = I - G (G^T G)^-1 G^T: apply to B's columns and y.
    const gtg = new Float64Array(49);
    for (let a = 0; a < m; a++) for (let u = 0; u < 7; u++) for (let v = 0; v < 7; v++) gtg[u * 7 + v] += g[a * 7 + u] * g[a * 7 + v];
    const gtgInv = spdInverse(gtg, 7);
    const project = (col: Float64Array) => {
      const gt = new Float64Array(7);
      for (let a = 0; a < m; a++) for (let u = 0; u < 7; u++) gt[u] += g[a * 7 + u] * col[a];
      const w = matVecRect(gtgInv, gt, 7);
      for (let a = 0; a < m; a++) {
        let s = 0;
        for (let u = 0; u < 7; u++) s += g[a * 7 + u] * w[u];
        col[a] -= s;
      }
    };
    const bp: Float64Array[] = [];
    for (let j = 0; j < n; j++) {
      const col = Float64Array.from(rows, (row) => b[row * n + j]);
      project(col);
      bp.push(col);
    }
    const yp = Float64Array.from(y);
    project(yp);
    const s2 = (noise / scale) ** 2;
    const h = new Float64Array(n * n), c = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      for (let j = i; j < n; j++) {
        let s = 0;
        for (let a = 0; a < m; a++) s += bp[i][a] * bp[j][a];
        h[i * n + j] = h[j * n + i] = s / s2;
      }
      let s = 0;
      for (let a = 0; a < m; a++) s += bp[i][a] * yp[a];
      c[i] = s / s2;
    }
    info.push(h);
    data.push(c);
  }
  return { n, p, info, data, lo, hi };
}

function matVecRect(a: Float64Array, x: ArrayLike<number>, n: number): Float64Array {
  return matVec(a, x, n);
}

/** How the sliders move (the header's model): A (null: I), Q^-1, the mean m and P0^-1. */
export interface MotionModel {
  transition: Mat | null;
  processInverse: Mat;
  mean: Float64Array;
  priorInverse: Mat;
}

/** The block-tridiagonal system K d = b of the model, factored (forward elimination), with an extra diagonal. */
class BlockTridiagonal {
  readonly sInv: Mat[] = [];
  readonly lower: Mat[] = [];  // L_t = K_{t,t-1}
  readonly gain: Mat[] = [];  // L_t S_{t-1}^-1
  constructor(readonly take: LinearTake, readonly model: MotionModel, readonly extra: Float64Array | null) {
    const { n, p } = take;
    const a = model.transition;
    const qi = model.processInverse;
    const atqa = a ? matMul(matMul(a, qi, n, true), a, n) : qi;
    const l = a ? matMul(qi, a, n).map((v) => -v) : qi.map((v) => -v);
    for (let t = 0; t < p; t++) {
      const d = Float64Array.from(take.info[t]);
      for (let i = 0; i < n * n; i++) {
        if (t >= 1) d[i] += qi[i];
        if (t < p - 1) d[i] += atqa[i];
        if (t === 0) d[i] += model.priorInverse[i];
      }
      if (extra) for (let j = 0; j < n; j++) d[j * n + j] += extra[j];
      if (t >= 1) {
        // S_t = D_t - L_t S_{t-1}^-1 L_t^T
        const g = matMul(l, this.sInv[t - 1], n);
        const corr = matMul(g, l, n, false, true);
        for (let i = 0; i < n * n; i++) d[i] -= corr[i];
        this.gain.push(g);
      } else this.gain.push(new Float64Array(0));
      this.lower.push(l);
      this.sInv.push(spdInverse(d, n));
    }
  }

  /** d (slider-major N x P) = K^-1 rhs (frame vectors). */
  solve(rhs: Float64Array[]): Float64Array[] {
    const { n, p } = this.take;
    const g: Float64Array[] = [];
    for (let t = 0; t < p; t++) {
      const v = Float64Array.from(rhs[t]);
      if (t >= 1) {
        const c = matVec(this.gain[t], g[t - 1], n);
        for (let i = 0; i < n; i++) v[i] -= c[i];
      }
      g.push(v);
    }
    const x: Float64Array[] = new Array(p);
    x[p - 1] = matVec(this.sInv[p - 1], g[p - 1], n);
    for (let t = p - 2; t >= 0; t--) {
      const v = Float64Array.from(g[t]);
      const c = matVec(this.lower[t + 1], x[t + 1], n, true);
      for (let i = 0; i < n; i++) v[i] -= c[i];
      x[t] = matVec(this.sInv[t], v, n);
    }
    return x;
  }

  /** The diagonal of K^-1 per frame (the posterior variances), by the backward recursion of selected inversion;
   * with `changes`, the sum over t >= 1 of Cov(d_t - d_{t-1}) (n x n) is added into it (EM's M-step). */
  variances(changes?: Float64Array): Float64Array[] {
    const { n, p } = this.take;
    const out: Float64Array[] = new Array(p);
    let sigma = this.sInv[p - 1];
    out[p - 1] = Float64Array.from({ length: n }, (_, j) => sigma[j * n + j]);
    for (let t = p - 2; t >= 0; t--) {
      // Sigma_t = S_t^-1 + S_t^-1 L_{t+1}^T Sigma_{t+1} L_{t+1} S_t^-1; Sigma_{t+1,t} = -Sigma_{t+1} L_{t+1} S_t^-1
      const w = matMul(this.lower[t + 1], this.sInv[t], n);  // L_{t+1} S_t^-1
      const cross = matMul(sigma, w, n).map((v) => -v);
      const next = matMul(matMul(w, sigma, n, true), w, n);
      const s = Float64Array.from(this.sInv[t]);
      for (let i = 0; i < n * n; i++) s[i] += next[i];
      if (changes)
        for (let i = 0; i < n; i++)
          for (let j = 0; j < n; j++) changes[i * n + j] += sigma[i * n + j] + s[i * n + j] - cross[i * n + j] - cross[j * n + i];
      sigma = s;
      out[t] = Float64Array.from({ length: n }, (_, j) => sigma[j * n + j]);
    }
    return out;
  }
}

/** Sums of the posterior covariances of the model's deviations (K^-1's blocks, by the backward recursion of
 * selected inversion): all = sum_t Sigma_t, first = Sigma_0, last = Sigma_{P-1}, cross = sum_{t>=1} Cov(d_t, d_{t-1})
 * (EM's M-step of the AR(1) model, Shumway & Stoffer 1982). */
function posteriorMoments(system: BlockTridiagonal): { all: Mat; first: Mat; last: Mat; cross: Mat } {
  const { n, p } = system.take;
  const all = new Float64Array(n * n), cross = new Float64Array(n * n);
  let sigma = system.sInv[p - 1];
  const last = Float64Array.from(sigma);
  for (let i = 0; i < n * n; i++) all[i] += sigma[i];
  for (let t = p - 2; t >= 0; t--) {
    const w = matMul(system.lower[t + 1], system.sInv[t], n);  // L_{t+1} S_t^-1
    const c = matMul(sigma, w, n);  // -Cov(d_{t+1}, d_t)
    const next = matMul(matMul(w, sigma, n, true), w, n);
    const s = Float64Array.from(system.sInv[t]);
    for (let i = 0; i < n * n; i++) {
      s[i] += next[i];
      cross[i] -= c[i];
      all[i] += s[i];
    }
    sigma = s;
  }
  return { all, first: Float64Array.from(sigma), last, cross };
}

/** Inverse of a general square matrix (Gauss-Jordan, partial pivoting). */
export function generalInverse(a: Mat, n: number): Mat {
  const m = Float64Array.from(a), out = new Float64Array(n * n);
  for (let i = 0; i < n; i++) out[i * n + i] = 1;
  for (let c = 0; c < n; c++) {
    let piv = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(m[r * n + c]) > Math.abs(m[piv * n + c])) piv = r;
    if (!(Math.abs(m[piv * n + c]) > 0)) throw new Error(`generalInverse: singular at ${c}`);
    for (let k = 0; k < n; k++) {
      [m[c * n + k], m[piv * n + k]] = [m[piv * n + k], m[c * n + k]];
      [out[c * n + k], out[piv * n + k]] = [out[piv * n + k], out[c * n + k]];
    }
    const d = m[c * n + c];
    for (let k = 0; k < n; k++) {
      m[c * n + k] /= d;
      out[c * n + k] /= d;
    }
    for (let r = 0; r < n; r++) {
      if (r === c) continue;
      const f = m[r * n + c];
      if (f === 0) continue;
      for (let k = 0; k < n; k++) {
        m[r * n + k] -= f * m[c * n + k];
        out[r * n + k] -= f * out[c * n + k];
      }
    }
  }
  return out;
}

/** The AR(1) fit's shape: a full transition, or one coefficient per slider (diagonal A). */
export type ArShape = 'full' | 'diagonal';

/**
 * A mean-reverting model fitted to the take itself by EM (no truth): s_t - mu = A (s_{t-1} - mu) + w_t,
 * w_t ~ N(0, Q), s_0 - mu ~ N(0, P0). E-step: the smoother (the block-tridiagonal solve) with its posterior
 * covariances, lag one included; M-step: [A b] by least squares of E[s_t] on [E[s_t-1]; 1] with the posterior
 * moments (b = (I - A) mu), Q from its residual moments, P0 the posterior covariance of the states about mu
 * (Shumway & Stoffer 1982, their AR(1) case; Ghahramani & Hinton 1996). The mean is kept within the box; A's
 * eigenvalues are held under `maxRoot` by shrinking A toward 0 (the model stays stationary). Starts from A = a0 I,
 * mu = start mean, Q = start.
 */
export function emAutoregressive(
  take: LinearTake,
  start: { mean: Float64Array; process: Mat; coefficient: number },
  iterations: number,
  shape: ArShape,
  onIteration?: (it: number, model: MotionModel, curves: Float64Array) => void,
): MotionModel {
  const { n, p } = take;
  const a0 = start.coefficient;
  let transition = new Float64Array(n * n);
  for (let j = 0; j < n; j++) transition[j * n + j] = a0;
  let q: Mat = Float64Array.from(start.process);
  let mean = Float64Array.from(start.mean);
  let p0: Mat = q.map((v) => v / (1 - a0 * a0));
  let model: MotionModel = { transition, processInverse: spdInverse(q, n), mean, priorInverse: spdInverse(p0, n) };
  for (let it = 0; it < iterations; it++) {
    const system = new BlockTridiagonal(take, model, null);
    const x = system.solve(rightHandSide(take, model.mean));
    const s = x.map((d) => d.map((v, j) => v + model.mean[j]));
    const mom = posteriorMoments(system);
    const m1 = p - 1;
    const syy = new Float64Array(n * n), sxx = new Float64Array(n * n), syx = new Float64Array(n * n);
    const sy = new Float64Array(n), sx = new Float64Array(n);
    for (let t = 1; t < p; t++)
      for (let i = 0; i < n; i++) {
        sy[i] += s[t][i];
        sx[i] += s[t - 1][i];
        for (let j = 0; j < n; j++) {
          syy[i * n + j] += s[t][i] * s[t][j];
          sxx[i * n + j] += s[t - 1][i] * s[t - 1][j];
          syx[i * n + j] += s[t][i] * s[t - 1][j];
        }
      }
    for (let i = 0; i < n * n; i++) {
      syy[i] += mom.all[i] - mom.first[i];
      sxx[i] += mom.all[i] - mom.last[i];
      syx[i] += mom.cross[i];
    }
    const ab = new Float64Array(n * (n + 1));
    if (shape === 'full') {
      const n1 = n + 1;
      const z = new Float64Array(n1 * n1);
      for (let i = 0; i < n; i++) {
        for (let j = 0; j < n; j++) z[i * n1 + j] = sxx[i * n + j];
        z[i * n1 + n] = z[n * n1 + i] = sx[i];
      }
      z[n * n1 + n] = m1;
      const zi = spdInverse(withRidge(z, n1, 1e-12), n1);
      for (let i = 0; i < n; i++)
        for (let j = 0; j < n1; j++) {
          let v = 0;
          for (let k = 0; k < n1; k++) v += (k < n ? syx[i * n + k] : sy[i]) * zi[k * n1 + j];
          ab[i * n1 + j] = v;
        }
    } else {
      // Per slider: s_t,j = a_j s_t-1,j + b_j, by its own 2 x 2 normal equations.
      for (let j = 0; j < n; j++) {
        const xx = sxx[j * n + j], xs = sx[j], yx = syx[j * n + j], ys = sy[j];
        const det = xx * m1 - xs * xs;
        const a = det > 0 ? (yx * m1 - ys * xs) / det : 0;
        ab[j * (n + 1) + j] = a;
        ab[j * (n + 1) + n] = (ys - a * xs) / m1;
      }
    }
    transition = new Float64Array(n * n);
    const b = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) transition[i * n + j] = ab[i * (n + 1) + j];
      b[i] = ab[i * (n + 1) + n];
    }
    // Q = (Syy - A Sxy - b sy^T - Syx A^T - sy b^T + A Sxx A^T + A sx b^T + b sx^T A^T + m1 b b^T) / m1: the
    // expected residual moments at the new [A b].
    const axx = matMul(matMul(transition, sxx, n), transition, n, false, true);
    const ayx = matMul(transition, syx, n, false, true);  // A Syx^T = A Sxy
    const ax = matVec(transition, sx, n);
    q = new Float64Array(n * n);
    for (let i = 0; i < n; i++)
      for (let j = 0; j < n; j++)
        q[i * n + j] =
          (syy[i * n + j] - ayx[i * n + j] - ayx[j * n + i] - b[i] * sy[j] - sy[i] * b[j] + axx[i * n + j] + ax[i] * b[j] + b[i] * ax[j] + m1 * b[i] * b[j]) / m1;
    for (let i = 0; i < n; i++) for (let j = 0; j < i; j++) q[i * n + j] = q[j * n + i] = 0.5 * (q[i * n + j] + q[j * n + i]);
    q = withRidge(q, n, 1e-9);
    // mu = (I - A)^-1 b, within the box.
    const ia = transition.map((v, i) => (i % (n + 1) === 0 ? 1 - v : -v));
    mean = matVec(generalInverse(ia, n), b, n).map((v, j) => Math.min(take.hi[j], Math.max(take.lo[j], v)));
    // P0: the states' posterior covariance about mu.
    p0 = Float64Array.from(mom.all);
    for (let t = 0; t < p; t++) for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) p0[i * n + j] += (s[t][i] - mean[i]) * (s[t][j] - mean[j]);
    p0 = withRidge(p0.map((v) => v / p), n, 1e-9);
    model = { transition, processInverse: spdInverse(q, n), mean, priorInverse: spdInverse(p0, n) };
    onIteration?.(it, model, toCurves(s, new Float64Array(n), n, p));
  }
  return model;
}

export interface SmootherResult {
  /** Slider-major N x P. */
  curves: Float64Array;
  /** Posterior variance per slider and frame, slider-major (unbounded model only). */
  variance?: Float64Array;
}

function toCurves(x: Float64Array[], mean: Float64Array, n: number, p: number): Float64Array {
  const out = new Float64Array(n * p);
  for (let t = 0; t < p; t++) for (let j = 0; j < n; j++) out[j * p + t] = x[t][j] + mean[j];
  return out;
}

function rightHandSide(take: LinearTake, mean: Float64Array): Float64Array[] {
  return take.data.map((c, t) => {
    const hm = matVec(take.info[t], mean, take.n);
    return c.map((v, j) => v - hm[j]);
  });
}

/** The unbounded smoother: the posterior mean (= the Kalman/RTS smoother) and its variances. */
export function gaussianSmoother(take: LinearTake, model: MotionModel): SmootherResult {
  const { n, p } = take;
  const system = new BlockTridiagonal(take, model, null);
  const x = system.solve(rightHandSide(take, model.mean));
  const v = system.variances();
  const variance = new Float64Array(n * p);
  for (let t = 0; t < p; t++) for (let j = 0; j < n; j++) variance[j * p + t] = v[t][j];
  return { curves: toCurves(x, model.mean, n, p), variance };
}

/**
 * The random walk's full process covariance Q estimated from the take itself by EM (Shumway & Stoffer 1982): the
 * E-step is the smoother, the M-step Q = mean_t E[(d_t - d_{t-1})(d_t - d_{t-1})^T] from its means and its
 * covariances (lag one included). No truth: the take's measurements only. Returns Q (n x n) after the iterations.
 */
export function emProcessCovariance(take: LinearTake, start: Mat, mean: Float64Array, iterations: number, onIteration?: (it: number, q: Mat, curves: Float64Array) => void): Mat {
  const { n, p } = take;
  const diffuse = new Float64Array(n * n);
  for (let j = 0; j < n; j++) diffuse[j * n + j] = 1e-4;
  let q = start;
  for (let it = 0; it < iterations; it++) {
    const model: MotionModel = { transition: null, processInverse: spdInverse(q, n), mean, priorInverse: diffuse };
    const system = new BlockTridiagonal(take, model, null);
    const x = system.solve(rightHandSide(take, mean));
    const sum = new Float64Array(n * n);
    system.variances(sum);
    for (let t = 1; t < p; t++)
      for (let i = 0; i < n; i++) {
        const di = x[t][i] - x[t - 1][i];
        for (let j = 0; j < n; j++) sum[i * n + j] += di * (x[t][j] - x[t - 1][j]);
      }
    q = sum.map((v) => v / (p - 1));
    for (let i = 0; i < n; i++) for (let j = 0; j < i; j++) q[i * n + j] = q[j * n + i] = 0.5 * (q[i * n + j] + q[j * n + i]);
    q = withRidge(q, n, 1e-9);
    onIteration?.(it, q, toCurves(x, mean, n, p));
  }
  return q;
}

/** The same model's MAP within the sliders' box, by ADMM (x: the model's solve, z: the box); iterations fixed. */
export function boundedSmoother(take: LinearTake, model: MotionModel, iterations = 400): SmootherResult {
  const { n, p } = take;
  // A per-slider penalty at the scale of the slider's curvature: the mean diagonal of H_t plus the process term.
  const rho = new Float64Array(n);
  for (let j = 0; j < n; j++) {
    let s = 0;
    for (let t = 0; t < p; t++) s += take.info[t][j * n + j];
    rho[j] = Math.max(1e-6, s / p + 2 * model.processInverse[j * n + j]);
  }
  const system = new BlockTridiagonal(take, model, rho);
  const base = rightHandSide(take, model.mean);
  const mean = model.mean;
  // z, u in deviations; z within [lo - m, hi - m].
  const unbounded = new BlockTridiagonal(take, model, null).solve(base);
  const z = unbounded.map((x) => x.map((v, j) => Math.min(take.hi[j] - mean[j], Math.max(take.lo[j] - mean[j], v))));
  const u = z.map(() => new Float64Array(n));
  const alpha = 1.6;  // over-relaxation (Boyd et al. 2011, 3.4.3)
  let x: Float64Array[] = z;
  for (let it = 0; it < iterations; it++) {
    const rhs = base.map((b, t) => b.map((v, j) => v + rho[j] * (z[t][j] - u[t][j])));
    x = system.solve(rhs);
    for (let t = 0; t < p; t++)
      for (let j = 0; j < n; j++) {
        const xr = alpha * x[t][j] + (1 - alpha) * z[t][j];
        const zn = Math.min(take.hi[j] - mean[j], Math.max(take.lo[j] - mean[j], xr + u[t][j]));
        u[t][j] += xr - zn;
        z[t][j] = zn;
      }
  }
  return { curves: toCurves(z, mean, n, p) };
}

/** Each slider's mean |curve - truth| over the frames (truth frame-major P x N, curves slider-major). */
export function sliderMae(curves: Float64Array, truth: Float64Array, n: number, p: number): Float64Array {
  const out = new Float64Array(n);
  for (let j = 0; j < n; j++) {
    let s = 0;
    for (let t = 0; t < p; t++) s += Math.abs(curves[j * p + t] - truth[t * n + j]);
    out[j] = s / p;
  }
  return out;
}

export function clampCurves(curves: Float64Array, lo: Float64Array, hi: Float64Array, p: number): Float64Array {
  return curves.map((v, i) => Math.min(hi[Math.floor(i / p)], Math.max(lo[Math.floor(i / p)], v)));
}

/** The truth's statistics: its per-frame changes' covariance (n x n, row-major), its mean and covariance. */
export function truthStatistics(truth: Float64Array, n: number, p: number) {
  const mean = new Float64Array(n);
  for (let t = 0; t < p; t++) for (let j = 0; j < n; j++) mean[j] += truth[t * n + j] / p;
  const change = new Float64Array(n * n), cov = new Float64Array(n * n);
  for (let t = 0; t < p; t++)
    for (let i = 0; i < n; i++) {
      const di = truth[t * n + i] - mean[i];
      const ci = t > 0 ? truth[t * n + i] - truth[(t - 1) * n + i] : 0;
      for (let j = 0; j < n; j++) {
        cov[i * n + j] += (di * (truth[t * n + j] - mean[j])) / p;
        if (t > 0) change[i * n + j] += (ci * (truth[t * n + j] - truth[(t - 1) * n + j])) / (p - 1);
      }
    }
  // Per slider AR(1) coefficient of the deviations, and the residuals' covariance.
  const ar = new Float64Array(n);
  for (let j = 0; j < n; j++) {
    let num = 0, den = 0;
    for (let t = 1; t < p; t++) {
      num += (truth[t * n + j] - mean[j]) * (truth[(t - 1) * n + j] - mean[j]);
      den += (truth[(t - 1) * n + j] - mean[j]) ** 2;
    }
    ar[j] = den > 0 ? Math.min(0.9999, num / den) : 0;
  }
  const residual = new Float64Array(n * n);
  for (let t = 1; t < p; t++)
    for (let i = 0; i < n; i++) {
      const ri = truth[t * n + i] - mean[i] - ar[i] * (truth[(t - 1) * n + i] - mean[i]);
      for (let j = 0; j < n; j++) residual[i * n + j] += (ri * (truth[t * n + j] - mean[j] - ar[j] * (truth[(t - 1) * n + j] - mean[j]))) / (p - 1);
    }
  return { mean, cov, change, ar, residual };
}

/** a + ridge * (mean diagonal) * I, a symmetric matrix made safely invertible. */
export function withRidge(a: Mat, n: number, ridge: number): Mat {
  let tr = 0;
  for (let j = 0; j < n; j++) tr += a[j * n + j] / n;
  const out = Float64Array.from(a);
  for (let j = 0; j < n; j++) out[j * n + j] += ridge * Math.max(tr, 1e-300);
  return out;
}

export { matMul, matVec };
