/** One settings row: a label and a select over the keys of `labels`, each shown by its label. */
export function LabelledSelect<T extends string>(props: {
  id: string;
  label: string;
  labels: Record<T, string>;
  value: T;
  onChange: (value: T) => void;
  disabled?: boolean;
  testId?: string;
  /** Tooltip of the label. */
  title?: string;
}) {
  const { id, label, labels, value, onChange, disabled, testId, title } = props;
  return (
    <div className="row">
      <label htmlFor={id} title={title}>
        {label}
      </label>
      <select id={id} value={value} disabled={disabled} onChange={(e) => onChange(e.target.value as T)} data-testid={testId}>
        {(Object.keys(labels) as T[]).map((key) => (
          <option key={key} value={key}>
            {labels[key]}
          </option>
        ))}
      </select>
    </div>
  );
}
