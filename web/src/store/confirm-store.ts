// A question the app asks before an action that would replace the user's work (opening another take or rig over
// solved curves and correction keys). One question at a time; the dialog (ui/ConfirmDialog.tsx) answers it.
// Framework-free: controllers await ask() and never see React.
import { createStore } from 'zustand/vanilla';

export interface Question {
  title: string;
  /** What would be replaced and how to get it back, one line each. */
  lines: string[];
  confirm: string;
  cancel: string;
}

export interface ConfirmState {
  question: Question | null;
  answer: ((yes: boolean) => void) | null;
}

export const confirmStore = createStore<ConfirmState>()(() => ({ question: null, answer: null }));

/** Shows the question and resolves with the user's answer. A newer question answers an open one "no". */
export function ask(question: Question): Promise<boolean> {
  confirmStore.getState().answer?.(false);
  return new Promise<boolean>((resolve) => {
    const answer = (yes: boolean) => {
      if (confirmStore.getState().answer !== answer) return;
      confirmStore.setState({ question: null, answer: null });
      resolve(yes);
    };
    confirmStore.setState({ question, answer });
  });
}

/** The dialog's buttons (and Enter / Esc). */
export function answer(yes: boolean): void {
  confirmStore.getState().answer?.(yes);
}
