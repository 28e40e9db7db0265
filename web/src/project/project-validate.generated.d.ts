// Types for ajv's generated standalone validators (project-validate.generated.js).
import type { ErrorObject } from 'ajv';

type Validator = ((data: unknown) => boolean) & { errors?: ErrorObject[] | null };
export const validateV0: Validator;
export const validateV1: Validator;
