// Groups a slider into a UI zone from its name (ARKit, FACS, viseme and our own names all mention the body part).
// A sidecar may set the zone explicitly; this is only the default.

const RULES: [RegExp, string][] = [
  [/brow/i, 'brows'],
  [/eye|lid|blink|squint|look/i, 'eyes'],
  [/tongue/i, 'tongue'],
  [/jaw|chin/i, 'jaw'],
  [/nose|nostril|sneer/i, 'nose'],
  [/cheek|puff/i, 'cheeks'],
  [/mouth|lip|smile|frown|dimple|funnel|pucker|press|stretch|^AA_VI_|^HB_/i, 'mouth'],
];

export function zoneForSliderName(name: string): string {
  for (const [pattern, zone] of RULES) if (pattern.test(name)) return zone;
  return 'other';
}
