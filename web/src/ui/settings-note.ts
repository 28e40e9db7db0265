// The note a closed settings section shows beside its title (Disclosure.tsx): whether its settings are the
// defaults, so a setting changed and folded away is never out of sight.

/** Which fields of `settings` differ from `defaults` (compared by value: arrays and records by their JSON). */
export function changedSettings<T extends object>(settings: T, defaults: T): (keyof T)[] {
  return (Object.keys(defaults) as (keyof T)[]).filter((key) => JSON.stringify(settings[key]) !== JSON.stringify(defaults[key]));
}

/** "defaults", "1 changed", "3 changed". */
export function settingsNote<T extends object>(settings: T, defaults: T): string {
  const n = changedSettings(settings, defaults).length;
  return n === 0 ? 'defaults' : `${n} changed`;
}
