// window.__glissoir: a typed, read-mostly view of the app for the Playwright tests (numbers, not pixels alone).
import type { AppController } from '../app/app-controller';
import { appStore } from '../store/app-store';

export function installTestHook(controller: AppController): void {
  const hook = {
    state: () => appStore.getState(),
    faceRect: () => controller.viewer?.faceScreenRect() ?? null,
  };
  (window as unknown as { __glissoir: typeof hook }).__glissoir = hook;
}
