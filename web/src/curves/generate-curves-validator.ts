// Generates curves-validate.generated.js, ajv's standalone ESM validator for CURVES_SCHEMA
// (web/src/curves/curves-schema.ts): the built app's Content-Security-Policy forbids eval, so ajv cannot compile a
// schema in the page. Run after the schema changes: npx tsx web/src/curves/generate-curves-validator.ts
// (curves-json.test.ts checks the committed file is current).
import { fileURLToPath } from 'node:url';
import { generateStandaloneValidator, writeValidatorWhenRun } from '../domain/standalone-validator';
import { CURVES_SCHEMA } from './curves-schema';

export const GENERATED_CURVES_VALIDATOR = fileURLToPath(new URL('./curves-validate.generated.js', import.meta.url));

export function generateCurvesValidator(): string {
  return generateStandaloneValidator({
    schema: CURVES_SCHEMA,
    generator: 'generate-curves-validator.ts',
    schemaFile: 'web/src/curves/curves-schema.ts',
    what: 'the curves validator',
    strict: false,
  });
}

writeValidatorWhenRun(import.meta.url, GENERATED_CURVES_VALIDATOR, generateCurvesValidator);
