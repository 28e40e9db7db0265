// Renders a rig posed by given slider curves, frame by frame, as a camera like the face tracker's would film it: the
// known truth for the whole chain (issue 27: render → Face Mesh → solve → the curves compared with the ones
// rendered; docs/tracking.md, "Known truth through the chain"). The rig is the TRUE rig (its own morphs and skinning,
// rig/apply-pose.ts, as the viewer shows it), in its own scene and WebGL context, never the one on screen.
//
// The camera is Face Mesh's: a 63° vertical field of view (the face geometry's perspective camera), looking at the
// face from the front, the face filling `faceHeightShare` of the picture's height (a webcam's framing, not a body
// shot: Rocketbox has a body). The head turns about the face's centre by a per-frame rotation (facecap's recorded
// head pose) so the tracker's pose stage is exercised. The default material ('skin', the variant the figures of
// docs/tracking.md are for) is skin-coloured, eyes dark (a mesh of their own, or the vertices on an eyeball joint),
// teeth light, the same on every rig; 'rig' keeps the rig's own materials, textured where the rig is (facecap's KTX2
// texture, transcoded as in the viewer: the copy is loaded with the app's KTX2 loader; Rocketbox's GLB has none).
import * as THREE from 'three';
import { applyPoseToScene } from '../rig/apply-pose';
import type { Rig } from '../rig/rig-model';
import { poseFromSliders } from '../rig/rig-pose';
import { faceBounds } from './framing';

export type RenderLighting = 'studio' | 'flat';
export type RenderMaterial = 'rig' | 'skin';

export interface RenderedTakeOptions {
  width: number;
  height: number;
  /** Face Mesh's camera (its face geometry assumes 63°). */
  verticalFovDegrees: number;
  /** The face box's height over the picture's height. */
  faceHeightShare: number;
  /** studio: sky/ground fill, a warm key from the front above, a soft fill; flat: mostly ambient, a weak front light. */
  lighting: RenderLighting;
  material: RenderMaterial;
  background: number;
}

export const RENDERED_TAKE_DEFAULTS: RenderedTakeOptions = {
  width: 640,
  height: 480,
  verticalFovDegrees: 63,
  faceHeightShare: 0.55,
  lighting: 'studio',
  material: 'skin',
  background: 0x7d8288,
};

/** The variant in words, for the figures: "640×480, studio light, skin material". */
export function describeRenderVariant(options: RenderedTakeOptions, textured = false): string {
  const material = options.material === 'skin' ? 'skin-coloured material (untextured)' : `the rig's own materials (${textured ? 'textured' : 'no texture'})`;
  return `${options.width}×${options.height}, ${options.verticalFovDegrees}° vertical, ${options.lighting} light, ${material}`;
}

/** Whether any material under root has a base colour map. */
export function hasTextures(root: THREE.Object3D): boolean {
  let found = false;
  root.traverse((o) => {
    const mesh = o as THREE.Mesh;
    if (mesh.isMesh) found ||= (Array.isArray(mesh.material) ? mesh.material : [mesh.material]).some((m) => (m as THREE.MeshStandardMaterial).map);
  });
  return found;
}

const SKIN = 0xd9a88c;
const EYE = 0x2e2119;
const TEETH = 0xece6d8;

function nameChain(object: THREE.Object3D): string {
  const names: string[] = [];
  for (let o: THREE.Object3D | null = object; o; o = o.parent) names.push(o.name);
  return names.join('/');
}

/** An eyeball's joint (Rocketbox's "Bip01 LEye"), not a lid's or a brow's. */
const EYE_JOINT = /eye(ball)?$/i;

/**
 * Per-vertex colours for a skinned mesh whose eyeballs are part of it (Rocketbox): the vertices weighted mostly to
 * an eyeball joint dark, the rest skin. Null when the mesh has no eyeball joint.
 */
function eyeVertexColours(mesh: THREE.SkinnedMesh): THREE.BufferAttribute | null {
  const eyes = new Set<number>();
  mesh.skeleton.bones.forEach((bone, i) => EYE_JOINT.test(bone.name) && eyes.add(i));
  const index = mesh.geometry.getAttribute('skinIndex');
  const weight = mesh.geometry.getAttribute('skinWeight');
  if (eyes.size === 0 || !index || !weight) return null;
  const [skin, eye] = [new THREE.Color(SKIN), new THREE.Color(EYE)];
  const colours = new Float32Array(index.count * 3);
  for (let v = 0; v < index.count; v++) {
    let w = 0;
    for (let c = 0; c < 4; c++) if (eyes.has(index.getComponent(v, c))) w += weight.getComponent(v, c);
    (w > 0.5 ? eye : skin).toArray(colours, v * 3);
  }
  return new THREE.BufferAttribute(colours, 3);
}

function skinMaterials(root: THREE.Object3D): THREE.Material[] {
  const made: THREE.Material[] = [];
  root.traverse((o) => {
    const mesh = o as THREE.Mesh;
    if (!mesh.isMesh) return;
    const chain = nameChain(mesh);
    const colours = (mesh as THREE.SkinnedMesh).isSkinnedMesh ? eyeVertexColours(mesh as THREE.SkinnedMesh) : null;
    if (colours) mesh.geometry.setAttribute('color', colours);
    const colour = colours ? 0xffffff : /eye(?!lash|brow)/i.test(chain) && !/head|body/i.test(mesh.name) ? EYE : /teeth|tooth/i.test(chain) ? TEETH : SKIN;
    const material = new THREE.MeshStandardMaterial({ color: colour, vertexColors: !!colours, roughness: colour === EYE ? 0.3 : 0.65, metalness: 0 });
    made.push(material);
    mesh.material = material;
  });
  return made;
}

function addLights(scene: THREE.Scene, lighting: RenderLighting, camera: THREE.Camera): void {
  if (lighting === 'flat') {
    scene.add(new THREE.AmbientLight(0xffffff, 2.2));
    const front = new THREE.DirectionalLight(0xffffff, 0.8);
    front.position.set(0, 0, 1);
    camera.add(front);
    return;
  }
  scene.add(new THREE.HemisphereLight(0xf2f4ff, 0x50463c, 1.3));
  // Key and fill ride with the camera, so the face is lit the same way whatever the rig's scale or place.
  const key = new THREE.DirectionalLight(0xfff1e0, 2.0);
  key.position.set(0.5, 0.7, 1);
  const fill = new THREE.DirectionalLight(0xe0e8ff, 0.7);
  fill.position.set(-0.8, 0.1, 0.8);
  camera.add(key, fill);
}

/**
 * The face's box at the pose on the scene: a blendshape head's own vertices (faceBounds takes a morph mesh's
 * geometry box, which holds every morph target's reach and came out about twice the head here), else faceBounds.
 */
function restFaceBox(root: THREE.Object3D): THREE.Box3 {
  root.updateMatrixWorld(true);
  const box = new THREE.Box3();
  root.traverse((o) => {
    const mesh = o as THREE.Mesh;
    if (mesh.isMesh && !(mesh as THREE.SkinnedMesh).isSkinnedMesh && mesh.morphTargetInfluences?.length) box.expandByObject(mesh, true);
  });
  return box.isEmpty() ? faceBounds(root) : box;
}

/**
 * One rig's frames. `rig` and `root` are a loaded rig of its own (rig/load-rig.ts), not the one on screen: posing it
 * moves its nodes. Call render() per frame, dispose() when done (it owns a WebGL context).
 */
export class RigFrameRenderer {
  readonly options: RenderedTakeOptions;
  readonly canvas: HTMLCanvasElement;
  /** The frames show the rig's own textures (material 'rig' on a textured rig). */
  readonly textured: boolean;
  private readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly camera: THREE.PerspectiveCamera;
  private readonly pivot = new THREE.Group();
  private readonly materials: THREE.Material[] = [];

  constructor(
    private readonly rig: Rig,
    root: THREE.Object3D,
    restValues: ArrayLike<number>,
    options: Partial<RenderedTakeOptions> = {},
  ) {
    this.options = { ...RENDERED_TAKE_DEFAULTS, ...options };
    const { width, height } = this.options;
    this.canvas = document.createElement('canvas');
    this.canvas.width = width;
    this.canvas.height = height;
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.renderer.setSize(width, height, false);
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.scene.background = new THREE.Color(this.options.background);
    if (this.options.material === 'skin') this.materials = skinMaterials(root);
    this.textured = hasTextures(root);

    // Frame the face at rest: the pivot sits at the face's centre, the rig hangs from it offset by that centre, so a
    // head rotation on the pivot turns the face about itself.
    applyPoseToScene(rig, poseFromSliders(rig, restValues));
    const face = restFaceBox(root);
    const centre = face.getCenter(new THREE.Vector3());
    const size = face.getSize(new THREE.Vector3());
    // The rig's own root may be one of its posed nodes (posing resets it), so the offset is a group of ours.
    const offset = new THREE.Group();
    offset.position.copy(centre).negate();
    offset.add(root);
    this.pivot.add(offset);
    this.pivot.position.copy(centre);
    this.scene.add(this.pivot);
    const fov = this.options.verticalFovDegrees;
    this.camera = new THREE.PerspectiveCamera(fov, width / height, 0.01, 1000);
    const tanHalf = Math.tan(THREE.MathUtils.degToRad(fov) / 2);
    const distance = size.y / (this.options.faceHeightShare * 2 * tanHalf);
    this.camera.near = distance / 100;
    this.camera.far = distance * 100;
    this.camera.position.copy(centre).add(new THREE.Vector3(0, 0, distance));
    this.camera.lookAt(centre);
    this.camera.updateProjectionMatrix();
    this.scene.add(this.camera);
    addLights(this.scene, this.options.lighting, this.camera);
  }

  /** Poses the rig with one frame's slider values (the rig's slider order) and head rotation (x, y, z, w), draws it. */
  draw(values: ArrayLike<number>, headRotation?: ArrayLike<number> | null): void {
    applyPoseToScene(this.rig, poseFromSliders(this.rig, values));
    if (headRotation) this.pivot.quaternion.set(headRotation[0], headRotation[1], headRotation[2], headRotation[3]).normalize();
    else this.pivot.quaternion.identity();
    this.renderer.render(this.scene, this.camera);
  }

  /** The frame last drawn, as a bitmap to hand to the tracker. */
  bitmap(): Promise<ImageBitmap> {
    return createImageBitmap(this.canvas);
  }

  dispose(): void {
    for (const m of this.materials) m.dispose();
    this.renderer.dispose();
    this.renderer.forceContextLoss();
  }
}
