// The questions a performance file leaves open (performance/import-questions.ts), waiting for the user's answers in
// the import dialog (ui/ImportDialog.tsx). One at a time; framework-free: the controller awaits ask().
import { createStore } from 'zustand/vanilla';
import type { ImportAnswers, ImportQuestions } from '../performance/import-questions';

export interface ImportQuestionState {
  questions: ImportQuestions | null;
  reply: ((answers: ImportAnswers | null) => void) | null;
}

export const importQuestionStore = createStore<ImportQuestionState>()(() => ({ questions: null, reply: null }));

/** Shows the questions; resolves with the answers, or null when the user cancels (a newer question cancels this one). */
export function askImport(questions: ImportQuestions): Promise<ImportAnswers | null> {
  importQuestionStore.getState().reply?.(null);
  return new Promise((resolve) => {
    const reply = (answers: ImportAnswers | null) => {
      if (importQuestionStore.getState().reply !== reply) return;
      importQuestionStore.setState({ questions: null, reply: null });
      resolve(answers);
    };
    importQuestionStore.setState({ questions, reply });
  });
}

export function replyImport(answers: ImportAnswers | null): void {
  importQuestionStore.getState().reply?.(answers);
}
