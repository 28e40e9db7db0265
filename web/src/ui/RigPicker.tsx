import { useEffect, useState, type ChangeEvent } from 'react';
import { appController, type DemoRig } from '../app/app-controller';
import { projectController } from '../app/project-controller';
import { useAppStore } from './use-app-store';
import { FileButton } from './FileButton';

/** Header control: choose a demo rig or open a glTF/GLB file. */
export function RigPicker() {
  const [demos, setDemos] = useState<DemoRig[]>([]);
  const [selected, setSelected] = useState('');
  // A rig opened from a file (or a project) is not a demo: show its name instead of the last demo chosen.
  const loadedName = useAppStore((s) => (s.rig.state === 'loaded' ? s.rig.rig.name : s.rig.state === 'error' ? (s.rig.previous?.name ?? null) : null));
  const loadedIsOther = loadedName !== null && demos.length > 0 && !demos.some((r) => r.file === loadedName);
  const shown = loadedIsOther ? 'other-file' : (demos.find((r) => r.file === loadedName)?.id ?? selected);

  useEffect(() => {
    appController
      .listDemoRigs()
      .then((list) => {
        setDemos(list.rigs);
        const initial = list.rigs.find((r) => r.id === list.default) ?? list.rigs[0];
        if (initial) {
          setSelected(initial.id);
          void appController.loadDemoRig(initial);
        }
      })
      .catch((error: Error) => console.warn(`demo rigs unavailable: ${error.message}`));
  }, []);

  const chooseDemo = (event: ChangeEvent<HTMLSelectElement>) => {
    const rig = demos.find((r) => r.id === event.target.value);
    setSelected(event.target.value);
    // Declined (or refused): the picker shows the rig still on screen.
    if (rig) void projectController.openDemoRig(rig).then(() => setSelected(appController.rigSource?.demo?.id ?? ''));
  };
  const openFile = (event: ChangeEvent<HTMLInputElement>) => {
    const files = Array.from(event.target.files ?? []);
    if (files.length > 0) void projectController.openRigFiles(files);
    event.target.value = '';
  };

  return (
    <div className="rig-picker">
      <label>
        Demo rig{' '}
        {/* Cut to fit the top bar (app.css): the whole name is its tooltip. */}
        <select value={shown} onChange={chooseDemo} data-testid="demo-rig-select" title={loadedIsOther ? `${loadedName} (file)` : (demos.find((r) => r.id === shown)?.name ?? '')}>
          {loadedIsOther && (
            <option value="other-file" disabled>
              {loadedName} (file)
            </option>
          )}
          {demos.map((r) => (
            <option key={r.id} value={r.id}>
              {r.name}
            </option>
          ))}
        </select>
      </label>
      <FileButton accept=".glb,.gltf,.json" multiple onChange={openFile} testId="rig-file-input" title="A glTF rig (.glb or .gltf), with its NAME.rig.json if it has one">
        Open rig…
      </FileButton>
    </div>
  );
}
