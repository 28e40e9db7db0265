import { useEffect, useRef, useState } from 'react';
import { useStore } from 'zustand';
import { LENGTH_UNITS, SIGNED_AXES, type LengthUnit, type SignedAxis } from '../performance/import-options';
import { answersProblem, type ImportAnswers } from '../performance/import-questions';
import { importQuestionStore, replyImport } from '../store/import-question-store';
import { useEscapeKey } from './use-escape-key';
import { ImportPreview } from './ImportPreview';

const cancel = () => replyImport(null);

/**
 * What a performance file does not say, asked before the take lands (store/import-question-store.ts): its axes,
 * its unit, its rate — each filled with the guess read off the points, so the user mostly confirms. Esc cancels
 * (nothing changes).
 */
export function ImportDialog() {
  const questions = useStore(importQuestionStore, (s) => s.questions);
  const [up, setUp] = useState<SignedAxis>('+y');
  const [forward, setForward] = useState<SignedAxis>('+z');
  const [units, setUnits] = useState<LengthUnit>('m');
  const [fps, setFps] = useState('30');
  const first = useRef<HTMLSelectElement | HTMLInputElement | null>(null);

  useEffect(() => {
    if (!questions) return;
    if (questions.axes) {
      setUp(questions.axes.up);
      setForward(questions.axes.forward);
    }
    if (questions.units) setUnits(questions.units.guess);
    if (questions.fps) setFps(String(questions.fps.guess));
    first.current?.focus();
  }, [questions]);
  useEscapeKey(questions !== null, cancel);
  if (!questions) return null;

  const answers: ImportAnswers = {
    ...(questions.axes ? { up, forward } : {}),
    ...(questions.units ? { units } : {}),
    ...(questions.fps ? { fps: Number(fps) } : {}),
  };
  const problem = answersProblem(answers);
  const axisSelect = (id: string, value: SignedAxis, set: (a: SignedAxis) => void, focus: boolean) => (
    <select id={id} value={value} onChange={(e) => set(e.target.value as SignedAxis)} data-testid={id} ref={focus ? (el) => void (first.current = el) : undefined}>
      {SIGNED_AXES.map((a) => (
        <option key={a} value={a}>
          {a}
        </option>
      ))}
    </select>
  );
  return (
    <div className="dialog-backdrop" data-testid="import-dialog">
      <form
        className="dialog"
        role="dialog"
        aria-modal="true"
        aria-labelledby="import-title"
        onSubmit={(e) => {
          e.preventDefault();
          if (!problem) replyImport(answers);
        }}
      >
        <h2 id="import-title">Opening {questions.file}</h2>
        {questions.axes && (
          <>
            <p>The file does not say which axis is up or which way the face looks. Guessed from the points: {questions.axes.why}.</p>
            <div className="dialog-fields">
              <label htmlFor="import-up">up axis</label>
              {axisSelect('import-up', up, setUp, true)}
              <label htmlFor="import-forward">the face looks along</label>
              {axisSelect('import-forward', forward, setForward, false)}
            </div>
          </>
        )}
        {questions.units && (
          <>
            <p>The file does not state its unit; {questions.units.why}.</p>
            <div className="dialog-fields">
              <label htmlFor="import-units">unit</label>
              <select id="import-units" value={units} onChange={(e) => setUnits(e.target.value as LengthUnit)} data-testid="import-units" ref={questions.axes ? undefined : (el) => void (first.current = el)}>
                {LENGTH_UNITS.map((u) => (
                  <option key={u} value={u}>
                    {u}
                  </option>
                ))}
              </select>
            </div>
          </>
        )}
        {questions.fps && (
          <>
            <p>The file has no time column and states no frame rate.</p>
            <div className="dialog-fields">
              <label htmlFor="import-fps">frames per second</label>
              <input id="import-fps" type="number" min={1} step="any" value={fps} onChange={(e) => setFps(e.target.value)} data-testid="import-fps" ref={questions.axes || questions.units ? undefined : (el) => void (first.current = el)} />
            </div>
          </>
        )}
        {questions.preview && (questions.axes || questions.units) && (
          <ImportPreview
            preview={questions.preview}
            up={questions.axes ? up : '+y'}
            forward={questions.axes ? forward : '+z'}
            unit={questions.units ? units : (questions.importedUnits ?? 'm')}
          />
        )}
        {problem && (
          <p className="error" role="alert">
            {problem}
          </p>
        )}
        <div className="dialog-buttons">
          <button type="button" onClick={() => replyImport(null)} data-testid="import-cancel">
            Cancel
          </button>
          <button type="submit" className="primary" disabled={problem !== null} data-testid="import-open">
            Open
          </button>
        </div>
      </form>
    </div>
  );
}
