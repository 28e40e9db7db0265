import { useEffect, useRef } from 'react';
import { useStore } from 'zustand';
import { answer, confirmStore } from '../store/confirm-store';
import { useEscapeKey } from './use-escape-key';

const keepOpen = () => answer(false);

/**
 * The app's question before replacing the user's work (store/confirm-store.ts): a modal dialog, the safe answer
 * focused, Enter on a button answers it, Esc keeps what is open.
 */
export function ConfirmDialog() {
  const question = useStore(confirmStore, (s) => s.question);
  const keep = useRef<HTMLButtonElement>(null);
  useEffect(() => {
    if (question) keep.current?.focus();
  }, [question]);
  useEscapeKey(question !== null, keepOpen);
  if (!question) return null;
  return (
    <div className="dialog-backdrop" data-testid="confirm-dialog">
      <div className="dialog" role="alertdialog" aria-modal="true" aria-labelledby="confirm-title" aria-describedby="confirm-lines">
        <h2 id="confirm-title">{question.title}</h2>
        <div id="confirm-lines">
          {question.lines.map((line) => (
            <p key={line}>{line}</p>
          ))}
        </div>
        <div className="dialog-buttons">
          <button type="button" ref={keep} onClick={() => answer(false)} data-testid="confirm-no">
            {question.cancel}
          </button>
          <button type="button" className="primary" onClick={() => answer(true)} data-testid="confirm-yes">
            {question.confirm}
          </button>
        </div>
      </div>
    </div>
  );
}
