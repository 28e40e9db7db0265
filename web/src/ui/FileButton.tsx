import { useRef, type ChangeEvent, type ReactNode } from 'react';

interface FileButtonProps {
  children: ReactNode;
  accept: string;
  onChange: (event: ChangeEvent<HTMLInputElement>) => void;
  /** The hidden input's test id (e2e specs set files on it); the button's is the same with `-button`. */
  testId: string;
  title?: string;
  multiple?: boolean;
}

/**
 * A file-open control that the keyboard reaches (issue 31 item 7): a real button (Tab, then Enter or Space) that
 * opens the browser's picker through a hidden file input. The label-wrapped input it replaces was skipped by Tab.
 */
export function FileButton({ children, accept, onChange, testId, title, multiple }: FileButtonProps) {
  const input = useRef<HTMLInputElement>(null);
  return (
    <>
      <button type="button" className="file-button" title={title} onClick={() => input.current?.click()} data-testid={`${testId}-button`}>
        {children}
      </button>
      <input ref={input} type="file" accept={accept} multiple={multiple} onChange={onChange} data-testid={testId} hidden />
    </>
  );
}
