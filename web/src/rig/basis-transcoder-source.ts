// Node only (the Vite plugin at build time, the tests): the Basis Universal transcoder that three ships
// (three/examples/jsm/libs/basis/) as a worker script that runs under the app's CSP, which has no 'unsafe-eval'.
//
// three's KTX2Loader builds its worker from a blob: URL (the glue's text and its own BasisWorker function joined at
// run time), which would need `worker-src blob:`; and the glue's embind builds two of its helpers from strings with
// the Function constructor (the invoker of each bound C++ function and the emval method caller), which needs
// 'unsafe-eval' wherever the worker gets a policy (a host sending the CSP as a header gives it one). Here the same
// worker text is made once, at build time, and served from our own origin (worker-src 'self'), with those two
// helpers replaced by closures that do what the generated code does — what emscripten's -sDYNAMIC_EXECUTION=0 emits.
// The result is checked: no Function constructor is left, and basis-transcoder-source.test.ts transcodes facecap's
// texture with it in a context where code generation from strings is off, where the unpatched glue throws EvalError.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import vm from 'node:vm';
import { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';

// KTX2Loader's statics (the worker function and the format tables it inlines), which @types/three leaves out.
const LOADER = KTX2Loader as unknown as {
  BasisWorker: () => void;
  EngineFormat: object;
  EngineType: object;
  TranscoderFormat: Record<string, number>;
  BasisFormat: object;
};
const RGBA32 = LOADER.TranscoderFormat.RGBA32;

const require = createRequire(import.meta.url);
const BASIS_LIBS = dirname(require.resolve('three/examples/jsm/libs/basis/basis_transcoder.js'));

/** The glue as three ships it. */
export function shippedTranscoderGlue(): string {
  return readFileSync(join(BASIS_LIBS, 'basis_transcoder.js'), 'utf8');
}

export function basisTranscoderWasm(): Buffer {
  return readFileSync(join(BASIS_LIBS, 'basis_transcoder.wasm'));
}

// Each helper from its first character to the end of its definition, in the minified glue three 0.187 ships.
const CRAFT_INVOKER = { start: 'function craftInvokerFunction(', end: 'return createNamedFunction(humanName,invokerFn)}' };
const METHOD_CALLER = { start: 'var __emval_get_method_caller=', end: 'return emval_addMethodCaller(createNamedFunction(functionName,invokerFunction))};' };

// The bound function's invoker: the arguments (and `this` for a method) to wire types, the C++ call, the
// destructors, the return value from its wire type — the body createJsInvoker writes as a string.
const CRAFT_INVOKER_CLOSURE = `function craftInvokerFunction(humanName,argTypes,classType,cppInvokerFunc,cppTargetFunc,isAsync){
  var argCount=argTypes.length;
  if(argCount<2){throwBindingError("argTypes array size mismatch! Must at least get return value and 'this' types!")}
  var isClassMethodFunc=argTypes[1]!==null&&classType!==null;
  var needsDestructorStack=usesDestructorStack(argTypes);
  var returns=argTypes[0].name!=="void";
  var expected=argCount-2;
  var invokerFn=function(...args){
    if(args.length!==expected){throwBindingError("function "+humanName+" called with "+args.length+" arguments, expected "+expected)}
    var destructors=needsDestructorStack?[]:null;
    var thisWired;
    var wired=[];
    if(isClassMethodFunc){thisWired=argTypes[1]["toWireType"](destructors,this)}
    for(var i=0;i<expected;++i){wired.push(argTypes[i+2]["toWireType"](destructors,args[i]))}
    var rv=isClassMethodFunc?cppInvokerFunc(cppTargetFunc,thisWired,...wired):cppInvokerFunc(cppTargetFunc,...wired);
    if(needsDestructorStack){runDestructors(destructors)}
    else{for(var i=isClassMethodFunc?1:2;i<argTypes.length;++i){if(argTypes[i].destructorFunction!==null){argTypes[i].destructorFunction(i===1?thisWired:wired[i-2])}}}
    if(returns){return argTypes[0]["fromWireType"](rv)}
  };
  return createNamedFunction(humanName,invokerFn)
}`;

// The emval method caller: kind 1 constructs, kind 0 calls with obj as this, otherwise the first argument is this
// (the generated code's "new func(...)" / "func.call(obj, ...)" / "func.call(arg0, ...)").
const METHOD_CALLER_CLOSURE = `var __emval_get_method_caller=(argCount,argTypes,kind)=>{
  var types=emval_lookupTypes(argCount,argTypes);
  var retType=types.shift();
  argCount--;
  var invokerFunction=(obj,func,destructorsRef,args)=>{
    var list=[];
    var offset=0;
    for(var i=0;i<argCount;++i){list.push(types[i].readValueFromPointer(args+offset));offset+=types[i]["argPackAdvance"]}
    var rv=kind===1?reflectConstruct(func,list):kind===0?func.apply(obj,list):func.apply(list[0],list.slice(1));
    if(!retType.isVoid){return emval_returnValue(retType,destructorsRef,rv)}
  };
  var functionName=\`methodCaller<(\${types.map(t=>t.name).join(", ")}) => \${retType.name}>\`;
  return emval_addMethodCaller(createNamedFunction(functionName,invokerFunction))
};`;

function replaceDefinition(glue: string, place: { start: string; end: string }, replacement: string): string {
  const start = glue.indexOf(place.start);
  const end = start < 0 ? -1 : glue.indexOf(place.end, start);
  if (start < 0 || end < 0) {
    throw new Error(`basis transcoder: ${place.start.replace(/[=(]$/, '')} not found as expected in three's basis_transcoder.js (three updated?): the eval-free patch needs revisiting`);
  }
  return glue.slice(0, start) + replacement + glue.slice(end + place.end.length);
}

/** The glue with its two string-built helpers replaced by closures; throws if any use of the Function constructor is left. */
export function evalFreeTranscoderGlue(glue = shippedTranscoderGlue()): string {
  const patched = replaceDefinition(replaceDefinition(glue, CRAFT_INVOKER, CRAFT_INVOKER_CLOSURE), METHOD_CALLER, METHOD_CALLER_CLOSURE);
  const left = patched.match(/newFunc\(Function\b|new Function\b|\beval\(/);
  if (left) throw new Error(`basis transcoder: "${left[0]}" is still in the patched glue: it would need 'unsafe-eval'`);
  return patched;
}

/** The worker script KTX2Loader.init() would put in a blob: URL, with the eval-free glue: a classic worker file. */
export function ktx2WorkerScript(): string {
  const fn = LOADER.BasisWorker.toString();
  return [
    '/* three KTX2Loader worker (three/examples/jsm/loaders/KTX2Loader.js) with the eval-free Basis transcoder glue; built by web/src/rig/basis-transcoder-source.ts */',
    'let _EngineFormat = ' + JSON.stringify(LOADER.EngineFormat),
    'let _EngineType = ' + JSON.stringify(LOADER.EngineType),
    'let _TranscoderFormat = ' + JSON.stringify(LOADER.TranscoderFormat),
    'let _BasisFormat = ' + JSON.stringify(LOADER.BasisFormat),
    evalFreeTranscoderGlue(),
    fn.substring(fn.indexOf('{') + 1, fn.lastIndexOf('}')),
  ].join('\n');
}

export interface BasisModule {
  initializeBasis(): void;
  KTX2File: new (bytes: Uint8Array) => {
    isValid(): boolean;
    getWidth(): number;
    getHeight(): number;
    startTranscoding(): boolean;
    getImageTranscodedSizeInBytes(level: number, layer: number, face: number, format: number): number;
    transcodeImage(dst: Uint8Array, level: number, layer: number, face: number, format: number, flags: number, channel0: number, channel1: number): boolean;
    close(): void;
    delete(): void;
  };
}

/**
 * The transcoder started in a fresh V8 context whose code generation from strings is off, as under a CSP without
 * 'unsafe-eval' (only WebAssembly compiles): the eval-free glue by default.
 */
export async function startTranscoderWithoutEval(glue = evalFreeTranscoderGlue()): Promise<BasisModule> {
  const context = vm.createContext({ console, TextDecoder }, { codeGeneration: { strings: false, wasm: true } });
  vm.runInContext(`${glue}\n;globalThis.BASIS = BASIS;`, context);
  const module = await new Promise<BasisModule>((resolve, reject) => {
    const m = { wasmBinary: basisTranscoderWasm(), onRuntimeInitialized: () => resolve(m as unknown as BasisModule), onAbort: reject };
    (context.BASIS as (m: object) => Promise<unknown>)(m).catch(reject);
  });
  module.initializeBasis();
  return module;
}

/** A KTX2 image's first level as RGBA8 (Basis's RGBA32 target), width × height × 4 bytes. */
export function transcodeToRgba(basis: BasisModule, ktx2: Uint8Array, fileName: string): { width: number; height: number; rgba: Uint8Array } {
  const file = new basis.KTX2File(ktx2);
  try {
    if (!file.isValid() || !file.startTranscoding()) throw new Error(`${fileName}: not a KTX2 image the Basis transcoder reads`);
    const rgba = new Uint8Array(file.getImageTranscodedSizeInBytes(0, 0, 0, RGBA32));
    if (!file.transcodeImage(rgba, 0, 0, 0, RGBA32, 0, -1, -1)) throw new Error(`${fileName}: the Basis transcoder failed on level 0`);
    return { width: file.getWidth(), height: file.getHeight(), rgba };
  } finally {
    file.close();
    file.delete();
  }
}
