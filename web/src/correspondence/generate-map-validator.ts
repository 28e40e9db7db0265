// Generates map-validate.generated.js, ajv's standalone ESM validator for MAP_SCHEMA (no eval at run time).
// Run after changing the schema: npx tsx web/src/correspondence/generate-map-validator.ts (a test checks it is current).
import { fileURLToPath } from 'node:url';
import { generateStandaloneValidator, writeValidatorWhenRun } from '../domain/standalone-validator';
import { MAP_SCHEMA } from './map-schema';

export const GENERATED_MAP_VALIDATOR = fileURLToPath(new URL('./map-validate.generated.js', import.meta.url));

export function generateMapValidator(): string {
  return generateStandaloneValidator({
    schema: MAP_SCHEMA,
    generator: 'generate-map-validator.ts',
    schemaFile: 'map-schema.ts',
    what: 'the map validator',
  });
}

writeValidatorWhenRun(import.meta.url, GENERATED_MAP_VALIDATOR, generateMapValidator);
