// A single file of one kind dropped anywhere on the page, taken in the capture phase: before the components' own
// drop handlers (performance files, rigs), which would otherwise take it. The drop hint is closed. Registered at
// module load by the controllers (projects, bundles); ui/use-file-drop.ts is the same for components.
export function onFileDrop(accepts: (file: File) => boolean, open: (file: File) => void): void {
  if (typeof window === 'undefined') return;
  window.addEventListener(
    'drop',
    (event) => {
      const files = Array.from(event.dataTransfer?.files ?? []);
      if (files.length !== 1 || !accepts(files[0])) return;
      event.preventDefault();
      event.stopImmediatePropagation();
      window.dispatchEvent(new DragEvent('dragleave', { dataTransfer: event.dataTransfer })); // closes the drop hint
      open(files[0]);
    },
    { capture: true },
  );
}
