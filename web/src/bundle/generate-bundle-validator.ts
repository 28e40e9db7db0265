// Generates bundle-validate.generated.js, ajv's standalone ESM validator for BUNDLE_MANIFEST_SCHEMA
// (bundle-manifest.ts): the built app's Content-Security-Policy forbids eval, so ajv cannot compile a schema in the
// page. Run after the schema changes: npx tsx web/src/bundle/generate-bundle-validator.ts (bundle.test.ts checks the
// committed file is current).
import { fileURLToPath } from 'node:url';
import { generateStandaloneValidator, writeValidatorWhenRun } from '../domain/standalone-validator';
import { BUNDLE_MANIFEST_SCHEMA } from './bundle-manifest';

export const GENERATED_BUNDLE_VALIDATOR = fileURLToPath(new URL('./bundle-validate.generated.js', import.meta.url));

export function generateBundleValidator(): string {
  return generateStandaloneValidator({
    schema: BUNDLE_MANIFEST_SCHEMA,
    generator: 'generate-bundle-validator.ts',
    schemaFile: 'web/src/bundle/bundle-manifest.ts',
    what: 'the bundle manifest validator',
  });
}

writeValidatorWhenRun(import.meta.url, GENERATED_BUNDLE_VALIDATOR, generateBundleValidator);
