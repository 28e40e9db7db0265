// Types for ajv's generated standalone validator (bundle-validate.generated.js).
import type { ErrorObject } from 'ajv';

declare const validate: ((data: unknown) => boolean) & { errors?: ErrorObject[] | null };
export default validate;
