import { useEffect, useRef } from 'react';

/**
 * A single file of the kind `accepts` dropped anywhere on the page is taken by `open`, in the capture phase: before
 * the rig drop zone (bubble phase), which would take any file. The drop hint is closed.
 */
export function useFileDrop(accepts: (file: File) => boolean, open: (file: File) => void): void {
  const handlers = useRef({ accepts, open });
  handlers.current = { accepts, open };
  useEffect(() => {
    const drop = (e: DragEvent) => {
      const files = Array.from(e.dataTransfer?.files ?? []);
      if (files.length !== 1 || !handlers.current.accepts(files[0])) return;
      e.preventDefault();
      e.stopPropagation();
      window.dispatchEvent(new DragEvent('dragleave', { dataTransfer: e.dataTransfer })); // closes the rig drop hint
      handlers.current.open(files[0]);
    };
    window.addEventListener('drop', drop, { capture: true });
    return () => window.removeEventListener('drop', drop, { capture: true });
  }, []);
}
