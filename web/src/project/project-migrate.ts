// Migrations of project files, one step per version: migrations[v] turns a valid version-v document into a
// version-(v + 1) one. project-io.ts validates each version against its own schema before stepping, so a step may
// rely on the shape it receives, and an error names the field in the file as the user wrote it.
import { DEFAULT_ZONES, type Zone } from '../domain/correspondence';
import { CORRECTION_DEFAULTS, RECORDED_CORRECTION_MODE_BEFORE_MODES } from '../store/corrections-store';
import { SOLVE_DEFAULTS } from '../store/timeline-store';
import { PROJECT_FORMAT } from './project-schema';

type Json = Record<string, unknown>;

interface BindingV0 {
  name: string;
  zone: string;
  mesh?: string;
  primitive?: number;
  vertex?: number;
}

/** Version 0 → 1: the bare binding array becomes a map with zones; keys move under corrections with default settings. */
function v0ToV1(doc: Json): Json {
  const bindings = doc.map as BindingV0[] | null;
  let map: Json | null = null;
  if (bindings) {
    // The draft had no zones of its own: the default zones, plus any zone id a binding used that they lack.
    const zones: Zone[] = DEFAULT_ZONES.map((z) => ({ ...z }));
    for (const b of bindings) if (!zones.some((z) => z.id === b.zone)) zones.push({ id: b.zone, label: b.zone, closed: false });
    const rig = (doc.rig as { name?: string } | null)?.name;
    map = { ...(rig ? { rig } : {}), zones, points: bindings.map((b) => ({ ...b })) };
  }
  return {
    format: PROJECT_FORMAT,
    version: 1,
    ...(doc.savedAt !== undefined ? { savedAt: doc.savedAt } : {}),
    rig: doc.rig,
    performance: doc.performance,
    map,
    solveSettings: { ...SOLVE_DEFAULTS, zoneWeights: {}, ...(doc.solveSettings as Json | undefined) },
    corrections: { settings: { ...CORRECTION_DEFAULTS, mode: RECORDED_CORRECTION_MODE_BEFORE_MODES }, keys: doc.keys ?? [] },
    results: doc.results ?? null,
  };
}

export const MIGRATIONS: Record<number, (doc: Json) => Json> = { 0: v0ToV1 };
