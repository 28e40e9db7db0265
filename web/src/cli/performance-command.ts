// `glissoir performance --performance P [...]`: import a performance and print one JSON object saying what was
// read (format, frames, rate, points, units, axes) and each point's dropout, so a user sees what the importer did
// before solving.
import { basename } from 'node:path';
import { parseArgs } from 'node:util';
import { dropoutStatistics } from '../performance/dropout-statistics';
import {
  importOptionsFromFlags,
  joinAxisArguments,
  PERFORMANCE_FLAGS,
  PERFORMANCE_FLAGS_USAGE,
} from '../performance/import-args';
import { importPerformance } from '../performance/import-performance';
import { importQuestions, suggestedFlags } from '../performance/import-questions';
import { readArrayBuffer } from '../node/read-array-buffer';

export const PERFORMANCE_USAGE = `usage: glissoir performance --performance FILE [options]
${PERFORMANCE_FLAGS_USAGE}`;

/** The JSON report of an imported performance (also used by tests). */
export function performanceReport(data: ArrayBuffer, fileName: string, flags: Parameters<typeof importOptionsFromFlags>[0]) {
  const options = importOptionsFromFlags(flags);
  const p = importPerformance(data, fileName, options);
  // What the app would ask before this take lands, with its guesses: the flags to give (import-questions.ts).
  const questions = importQuestions(fileName, p, null, options);
  const stats = dropoutStatistics(p);
  const round = (v: number, digits: number) => Number(v.toFixed(digits));
  return {
    file: fileName,
    format: p.conversion!.format,
    frames: p.frameCount,
    firstFrame: p.frameNumbers[0],
    lastFrame: p.frameNumbers[p.frameCount - 1],
    fps: p.fps,
    duration: round(p.times[p.frameCount - 1] - p.times[0], 6),
    points: p.pointNames.length,
    layout: p.layout ?? null,
    units: { source: p.conversion!.sourceUnits, from: p.conversion!.unitsFrom, metresPerUnit: p.conversion!.metresPerUnit },
    axes: { up: p.conversion!.sourceUp, forward: p.conversion!.sourceForward, from: p.conversion!.axesFrom },
    fpsFrom: p.conversion!.fpsFrom,
    trim: p.conversion!.trim,
    gapFill: { method: p.conversion!.gapFill, filledSamples: p.conversion!.filledSamples },
    warnings: p.conversion!.warnings,
    ...(questions ? { suggested: { flags: suggestedFlags(questions), why: [questions.axes?.why, questions.units?.why].filter(Boolean).join('; ') } } : {}),
    dropout: {
      missingSamples: stats.missingSamples,
      fraction: round(stats.missingSamples / Math.max(1, stats.frames * stats.points), 6),
      completeFrames: stats.completeFrames,
      emptyFrames: stats.emptyFrames,
      perPoint: stats.perPoint.map((s) => ({ ...s, fraction: round(s.fraction, 6) })),
    },
  };
}

export async function performanceCommand(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args: joinAxisArguments(args),
    options: { ...PERFORMANCE_FLAGS, help: { type: 'boolean' } },
    strict: true,
  });
  if (values.help) {
    process.stdout.write(`${PERFORMANCE_USAGE}\n`);
    return 0;
  }
  if (!values.performance) {
    process.stderr.write(`glissoir performance: --performance FILE is required\n${PERFORMANCE_USAGE}\n`);
    return 2;
  }
  const data = readArrayBuffer(values.performance);
  const report = performanceReport(data, basename(values.performance), values);
  process.stdout.write(`${JSON.stringify(report)}\n`);
  return 0;
}
