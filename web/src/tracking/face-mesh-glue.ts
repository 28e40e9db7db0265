// The @mediapipe/face_mesh files as the build ships them (docs/tracking.md, "No eval"): each checked against the
// SHA-256 of the pinned release, and the two emscripten glue files rewritten so that nothing builds a function from
// a string. Their embind runtime does it in three places — `createNamedFunction` (only to give a wrapper a name),
// `craftInvokerFunction` (the per-signature invoker of every bound C++ function and method) and
// `__emval_get_method_caller` (JS methods called from C++) — and the app's policy refuses it (no 'unsafe-eval').
// Each is replaced by a closure doing what the generated source did, in the same order, with the same arguments:
// the shape of emscripten's own `-sDYNAMIC_EXECUTION=0` path (src/embind/embind.js, src/embind/emval.js), written
// here without its shared argument arrays (a re-entrant call cannot overwrite another's). The rewrite is located by
// the functions' first and next declarations in a file whose hash is pinned: another release fails the build with
// the file named, never ships half-patched. Node only (the Vite plugin and the CLI).
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { FACE_MESH_FILES, FACE_MESH_VERSION } from './tracker-protocol';

export type FaceMeshFile = (typeof FACE_MESH_FILES)[number];

/** SHA-256 of each file of @mediapipe/face_mesh 0.4.1633559619, as npm installs it. */
export const FACE_MESH_SHA256: Record<FaceMeshFile, string> = {
  'face_mesh.js': '5db8555ac80ca2ad7366fbb3ea53c0d0959609fc9abb7b8be37a74ec1ac4ba9c',
  'face_mesh.binarypb': '139546bf05aebb33e2611b6b945f3a1629c316ca924e33cec1547c85ddef9f53',
  'face_mesh_solution_packed_assets.data': 'dbe5905c582c0462cdaea17e7e6ecea92edaa8cccc515c5e2e7291f2cbb5fb99',
  'face_mesh_solution_packed_assets_loader.js': 'e5de8685b299184813f7cec668e499023937ae521b70f60cd0fc4832930446e0',
  'face_mesh_solution_simd_wasm_bin.js': 'ca291877afb9c13308cf6be42f23cd39f1adf0036bb63ecad2ce16073bcf07c7',
  'face_mesh_solution_simd_wasm_bin.wasm': 'fb9e9cfe8b83a914e40eab2efd3b0d92a61f82a7c968589f223ab2a7e331d314',
  'face_mesh_solution_wasm_bin.js': '0a532ae8450e7e5f2788cc92ad190210f721446d3fd9cb259fdda958e66102c1',
  'face_mesh_solution_wasm_bin.wasm': '54522fa25c505bf094242f969b4e4919125eb0dadccb568f2af171bbd65865f9',
};

/** Code that builds a function from a string: none of it may be left in a file we ship. */
export const DYNAMIC_CODE = /\bnew\s+Function\b|\bnew_\(\s*Function\b|(?<![.\w$])eval\s*\(|(?<![.\w$])Function\s*\(/;

// Each replacement is ES5 in the glue's own (sloppy) scope, using its helpers: makeLegalFunctionName,
// throwBindingError, runDestructors, __emval_lookupTypes, __emval_addMethodCaller.

// The generated wrapper: `function NAME() { "use strict"; return body.apply(this, arguments); }`. The same strict
// body, its name set on the function (a function's name is configurable) instead of written in source.
const createNamedFunction = `function createNamedFunction(name,body){name=makeLegalFunctionName(name);\
var named=function(){"use strict";return body.apply(this,arguments)};\
Object.defineProperty(named,"name",{value:name});return named}`;

// The generated invoker checks the argument count, wires `this` (a method) then each argument with its type's
// toWireType (into a fresh destructor list when any type needs one, else null), calls invoker(fn, this?, args…),
// runs the destructors (the list, or each type's destructorFunction as bound when crafted) and returns the result
// through the return type's fromWireType. So does this closure; the types are captured when it is crafted, as the
// generated source bound them.
const craftInvokerFunction = `function craftInvokerFunction(humanName,argTypes,classType,cppInvokerFunc,cppTargetFunc){\
var argCount=argTypes.length;\
if(argCount<2){throwBindingError("argTypes array size mismatch! Must at least get return value and 'this' types!")}\
var isClassMethodFunc=argTypes[1]!==null&&classType!==null;\
var needsDestructorStack=false;\
for(var i=1;i<argTypes.length;++i){if(argTypes[i]!==null&&argTypes[i].destructorFunction===undefined){needsDestructorStack=true;break}}\
var returns=argTypes[0].name!=="void";\
var expected=argCount-2;\
var retType=argTypes[0];var classParam=argTypes[1];var types=argTypes.slice(2);\
var dtors=[];\
if(!needsDestructorStack){for(var i=isClassMethodFunc?1:2;i<argTypes.length;++i){if(argTypes[i].destructorFunction!==null){dtors.push([i,argTypes[i].destructorFunction])}}}\
var invokerFunction=function(){\
if(arguments.length!==expected){throwBindingError("function "+humanName+" called with "+arguments.length+" arguments, expected "+expected+" args!")}\
var destructors=needsDestructorStack?[]:null;\
var call=[cppTargetFunc];var thisWired;\
if(isClassMethodFunc){thisWired=classParam.toWireType(destructors,this);call.push(thisWired)}\
var wired=new Array(expected);\
for(var i=0;i<expected;++i){wired[i]=types[i].toWireType(destructors,arguments[i]);call.push(wired[i])}\
var rv=cppInvokerFunc.apply(null,call);\
if(needsDestructorStack){runDestructors(destructors)}else{\
for(var d=0;d<dtors.length;++d){var dtor=dtors[d][1];dtor(dtors[d][0]===1?thisWired:wired[dtors[d][0]-2])}}\
if(returns){var ret=retType.fromWireType(rv);return ret}};\
Object.defineProperty(invokerFunction,"name",{value:makeLegalFunctionName(humanName)});\
Object.defineProperty(invokerFunction,"length",{value:expected});\
return invokerFunction}`;

// The generated method caller reads each argument from the packed argument block at the offsets its types' sizes
// give, calls handle[name](args…) on the handle, deletes the arguments whose type says so, and wires the result
// back unless it is void. The same, offsets and flags computed once when the caller is made.
const emvalGetMethodCaller = `function __emval_get_method_caller(argCount,argTypes){\
var types=__emval_lookupTypes(argCount,argTypes);\
var retType=types[0];\
var signatureName=retType.name+"_$"+types.slice(1).map(function(t){return t.name}).join("_")+"$";\
var argTypeList=types.slice(1);var offsets=[];var offset=0;\
for(var i=0;i<argCount-1;++i){offsets.push(offset);offset+=types[i+1]["argPackAdvance"]}\
var deletes=argTypeList.map(function(t){return !!t["deleteObject"]});\
var returns=!retType.isVoid;\
var invokerFunction=function(handle,name,destructors,args){\
var values=new Array(argCount-1);\
for(var i=0;i<argCount-1;++i){values[i]=argTypeList[i].readValueFromPointer(args+offsets[i])}\
var rv=Function.prototype.apply.call(handle[name],handle,values);\
for(var i=0;i<argCount-1;++i){if(deletes[i]){argTypeList[i].deleteObject(values[i])}}\
if(returns){return retType.toWireType(destructors,rv)}};\
Object.defineProperty(invokerFunction,"name",{value:makeLegalFunctionName("methodCaller_"+signatureName)});\
return __emval_addMethodCaller(invokerFunction)}`;

/** Where each replaced function starts, what follows it in the pinned glue, and its replacement. */
const GLUE_REWRITES: { start: string; next: string; replacement: string }[] = [
  { start: 'function createNamedFunction(', next: 'var emval_free_list', replacement: createNamedFunction },
  { start: 'function craftInvokerFunction(', next: 'function heap32VectorToArray(', replacement: craftInvokerFunction },
  { start: 'function __emval_get_method_caller(', next: 'function __emval_incref(', replacement: emvalGetMethodCaller },
];

const GLUE_FILES: readonly FaceMeshFile[] = ['face_mesh_solution_simd_wasm_bin.js', 'face_mesh_solution_wasm_bin.js'];

function sha256(bytes: Uint8Array): string {
  return createHash('sha256').update(bytes).digest('hex');
}

/** The glue with its three string-built functions replaced by closures; throws naming the file if it is not the one pinned. */
export function rewriteGlue(name: string, source: string): string {
  let out = source;
  for (const { start, next, replacement } of GLUE_REWRITES) {
    const at = out.indexOf(start);
    const end = at < 0 ? -1 : out.indexOf(next, at);
    if (at < 0 || end < 0 || out.indexOf(start, at + 1) >= 0) {
      throw new Error(`face-mesh-glue: ${name}: \`${start.slice(9, -1)}\` is not where the pinned glue has it; the no-eval rewrite (web/src/tracking/face-mesh-glue.ts) needs checking against this file`);
    }
    out = out.slice(0, at) + replacement + out.slice(end);
  }
  const left = DYNAMIC_CODE.exec(out);
  if (left) throw new Error(`face-mesh-glue: ${name} still builds code from a string after the rewrite ("${out.slice(Math.max(0, left.index - 60), left.index + 40)}")`);
  return out;
}

export function faceMeshPackageDir(): string {
  const require = createRequire(import.meta.url);
  return dirname(require.resolve('@mediapipe/face_mesh/package.json'));
}

/**
 * A Face Mesh file as we serve it: the pinned bytes, the glue rewritten. Throws, naming the file, when the
 * installed file is not the pinned release's (an upgrade is a decision: check the rewrite, then the hashes here).
 */
export function faceMeshFile(name: FaceMeshFile, dir = faceMeshPackageDir()): Buffer {
  const path = join(dir, name);
  const bytes = readFileSync(path);
  const digest = sha256(bytes);
  if (digest !== FACE_MESH_SHA256[name]) {
    throw new Error(
      `face-mesh-glue: ${path} has SHA-256 ${digest}, not that of @mediapipe/face_mesh ${FACE_MESH_VERSION} (${FACE_MESH_SHA256[name]}): ` +
        'the tracker ships only the pinned release, its glue rewritten without eval (web/src/tracking/face-mesh-glue.ts); check the rewrite against the new files, then update the version and the hashes',
    );
  }
  if (!GLUE_FILES.includes(name)) return bytes;
  return Buffer.from(rewriteGlue(name, bytes.toString('utf8')), 'utf8');
}
