// The Face Mesh glue without eval (face-mesh-glue.ts): the pinned files pass and come out with no code built from
// a string; another file is refused by name; and the three rewritten embind functions do what the generated ones
// did — the same calls on the same types, in the same order, with the same results, names and errors — run side by
// side on the pinned glue's own text (in a Node vm context, where the original may still build its functions).
import { copyFileSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createContext, runInContext } from 'node:vm';
import { describe, expect, it } from 'vitest';
import { DYNAMIC_CODE, FACE_MESH_SHA256, faceMeshFile, faceMeshPackageDir, rewriteGlue, type FaceMeshFile } from './face-mesh-glue';
import { FACE_MESH_FILES } from './tracker-protocol';

const GLUE: FaceMeshFile = 'face_mesh_solution_simd_wasm_bin.js';
const original = readFileSync(join(faceMeshPackageDir(), GLUE), 'utf8');

/** The glue's embind helpers and the three functions, from `source`, in a context of their own. */
function embind(source: string) {
  const pick = (start: string, next: string) => {
    const at = source.indexOf(start);
    return source.slice(at, source.indexOf(next, at));
  };
  const code = [
    'var char_0=48,char_9=57;',
    'function throwBindingError(message){throw new Error(message)}',
    'function __emval_lookupTypes(argCount,argTypes){return argTypes.slice(0,argCount)}',
    'function __emval_addMethodCaller(caller){return caller}',
    pick('function runDestructors(', 'function simpleReadValueFromPointer('),
    pick('function makeLegalFunctionName(', 'function createNamedFunction('),
    pick('function createNamedFunction(', 'var emval_free_list'),
    pick('function new_(', 'function heap32VectorToArray('),
    pick('function __emval_get_method_caller(', 'function __emval_incref('),
  ].join('\n');
  const context = createContext({});
  runInContext(code, context);
  return context as {
    createNamedFunction(name: string, body: (...a: unknown[]) => unknown): (...a: unknown[]) => unknown;
    craftInvokerFunction(humanName: string, argTypes: (object | null)[], classType: object | null, invoker: (...a: unknown[]) => unknown, fn: unknown): (...a: unknown[]) => unknown;
    __emval_get_method_caller(argCount: number, argTypes: object[]): (handle: object, name: string, destructors: unknown[] | null, args: number) => unknown;
  };
}

/** Wire types that log every call: toWireType, fromWireType, destructors, reads from the argument pack. */
function types(log: unknown[][]) {
  const type = (name: string, destructorFunction: ((p: unknown) => void) | null | undefined, extra: object = {}) => ({
    name,
    destructorFunction,
    argPackAdvance: 8,
    toWireType(destructors: unknown[] | null, value: unknown) {
      log.push(['toWire', name, value, destructors === null ? null : destructors.length]);
      if (destructors) destructors.push((p: unknown) => log.push(['runDestructor', name, p]), `${name}:${String(value)}`);
      return `${name}<${String(value)}>`;
    },
    fromWireType(wired: unknown) {
      log.push(['fromWire', name, wired]);
      return `${name}(${String(wired)})`;
    },
    readValueFromPointer(pointer: number) {
      log.push(['read', name, pointer]);
      return pointer * 2;
    },
    ...extra,
  });
  return {
    void: { ...type('void', null), isVoid: true },
    int: type('int', null),
    str: type('std::string', function (this: unknown, p: unknown) {
      log.push(['dtor', 'std::string', p, this === undefined || this === globalThis ? 'plain call' : 'method call']);
    }),
    val: type('emscripten::val', undefined, { deleteObject: (v: unknown) => log.push(['delete', v]) }),
    cls: type('FaceMesh*', null),
  };
}

/** What a run did: its log, its result or error, and the crafted function's name and length. */
function run(source: string, scenario: (e: ReturnType<typeof embind>, t: ReturnType<typeof types>, log: unknown[][]) => { fn: { name: string; length: number }; call: () => unknown }) {
  const log: unknown[][] = [];
  const { fn, call } = scenario(embind(source), types(log), log);
  let result: unknown;
  try {
    result = call();
  } catch (error) {
    result = `threw ${(error as Error).message}`;
  }
  return { log, result, name: fn.name, length: fn.length };
}

const rewritten = rewriteGlue(GLUE, original);
const invoker = (log: unknown[][]) => (...args: unknown[]) => {
  log.push(['invoker', ...args]);
  return 'rv';
};

const scenarios: Record<string, Parameters<typeof run>[1]> = {
  'a free function, no destructor stack': (e, t, log) => {
    const fn = e.craftInvokerFunction('detect faces', [t.int, null, t.int, t.str], null, invoker(log), 'fnPtr');
    return { fn, call: () => fn(3, 'abc') };
  },
  'a method returning void, a type that needs the destructor stack': (e, t, log) => {
    const fn = e.craftInvokerFunction('FaceMesh.send', [t.void, t.cls, t.val, t.int], {}, invoker(log), 'ctx');
    return { fn, call: () => fn.call({ self: 1 }, { image: 1 }, 7) };
  },
  'a method with a bound destructor on this and an argument': (e, t, log) => {
    const fn = e.craftInvokerFunction('FaceMesh.setOptions', [t.int, { ...t.str, name: 'Graph*' }, t.str], {}, invoker(log), 'ctx');
    return { fn, call: () => fn.call({ self: 2 }, 'opts') };
  },
  'a call with the wrong argument count': (e, t, log) => {
    const fn = e.craftInvokerFunction('1bad name', [t.int, null, t.int], null, invoker(log), 'fnPtr');
    return { fn, call: () => fn(1, 2) };
  },
  'a constructor (no class type), as embind registers one': (e, t, log) => {
    const fn = e.craftInvokerFunction('FaceMesh', [t.cls, null, t.int, t.int], null, invoker(log), 'rawConstructor');
    return { fn, call: () => fn(640, 480) };
  },
  'a JS method called from C++, its arguments read from the pack': (e, t, log) => {
    const caller = e.__emval_get_method_caller(3, [t.int, t.int, t.val]);
    const handle = { onResults(a: unknown, b: unknown) { log.push(['method', this === handle, a, b]); return 9; } };
    return { fn: caller, call: () => caller(handle, 'onResults', [], 1000) };
  },
  'a void JS method with no arguments': (e, t, log) => {
    const caller = e.__emval_get_method_caller(1, [t.void]);
    const handle = { close() { log.push(['close', this === handle]); } };
    return { fn: caller, call: () => caller(handle, 'close', null, 0) };
  },
  'a named wrapper used as a constructor': (e) => {
    const Ctor = e.createNamedFunction('Face Mesh', function (this: { made?: boolean }, x: unknown) {
      this.made = true;
      return x;
    }) as unknown as new (x: unknown) => { made?: boolean };
    return { fn: Ctor, call: () => [new Ctor(undefined).made, new Ctor({ own: 1 }), (Ctor as unknown as (x: unknown) => unknown)('plain')] };
  },
};

describe('Face Mesh glue without eval', () => {
  it('the pinned files pass, and the glue comes out without code built from a string, changed only in the three functions', () => {
    for (const name of FACE_MESH_FILES) {
      const served = faceMeshFile(name);
      if (!name.endsWith('_wasm_bin.js')) {
        expect(served.equals(readFileSync(join(faceMeshPackageDir(), name))), name).toBe(true);
        continue;
      }
      const text = served.toString('utf8');
      expect(DYNAMIC_CODE.test(readFileSync(join(faceMeshPackageDir(), name), 'utf8')), name).toBe(true);
      expect(DYNAMIC_CODE.exec(text), name).toBeNull();
      // Outside the three functions, the file is the pinned one.
      const outside = (s: string) => s.replace(/function (createNamedFunction|craftInvokerFunction|__emval_get_method_caller)\(.*?(?=var emval_free_list|function heap32VectorToArray\(|function __emval_incref\()/gs, '');
      expect(outside(text)).toBe(outside(readFileSync(join(faceMeshPackageDir(), name), 'utf8')));
    }
  });

  it('a file that is not the pinned one is refused by name, and so is a glue whose functions moved', () => {
    const dir = mkdtempSync(join(tmpdir(), 'face-mesh-'));
    copyFileSync(join(faceMeshPackageDir(), GLUE), join(dir, GLUE));
    writeFileSync(join(dir, GLUE), `${original}\n`);
    expect(() => faceMeshFile(GLUE, dir)).toThrow(`${join(dir, GLUE)} has SHA-256 `);
    expect(() => faceMeshFile(GLUE, dir)).toThrow(`not that of @mediapipe/face_mesh 0.4.1633559619 (${FACE_MESH_SHA256[GLUE]})`);
    expect(() => rewriteGlue('next.js', original.replace('function craftInvokerFunction(', 'function craftInvoker('))).toThrow('face-mesh-glue: next.js: `craftInvokerFunction` is not where the pinned glue has it');
  });

  for (const [what, scenario] of Object.entries(scenarios)) {
    it(`does what the generated function did: ${what}`, () => {
      const before = run(original, scenario);
      const after = run(rewritten, scenario);
      expect(after).toEqual(before);
      expect(before.log.length + String(before.result).length).toBeGreaterThan(0);
    });
  }
});
