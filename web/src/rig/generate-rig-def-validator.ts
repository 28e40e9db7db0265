// Generates rig-def-validate.generated.js, ajv's standalone ESM validator for RIG_DEF_SCHEMA.
// Run after changing the schema: npx tsx web/src/rig/generate-rig-def-validator.ts (a test checks it is current).
import { fileURLToPath } from 'node:url';
import { generateStandaloneValidator, writeValidatorWhenRun } from '../domain/standalone-validator';
import { RIG_DEF_SCHEMA } from './rig-def-schema';

export const GENERATED_VALIDATOR = fileURLToPath(new URL('./rig-def-validate.generated.js', import.meta.url));

export function generateRigDefValidator(): string {
  return generateStandaloneValidator({
    schema: RIG_DEF_SCHEMA,
    generator: 'generate-rig-def-validator.ts',
    schemaFile: 'rig-def-schema.ts',
    what: 'the rig.json validator',
  });
}

writeValidatorWhenRun(import.meta.url, GENERATED_VALIDATOR, generateRigDefValidator);
