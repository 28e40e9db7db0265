import { useEffect } from 'react';
import { useStore } from 'zustand';
import { dismiss, noticeStore, startNotices } from '../store/notice-store';

/**
 * The newest problem in full, over the top of the stage where the user looks (store/notice-store.ts); older ones
 * under it, smaller. Each goes when its part is fine again, or with its ×.
 */
export function NoticeBar() {
  useEffect(() => startNotices(), []);
  const notices = useStore(noticeStore, (s) => s.notices);
  if (notices.length === 0) return null;
  return (
    <div className="notice-bar" role="alert" data-testid="notices">
      {notices.map((n, i) => (
        <div key={n.id} className={i === 0 ? 'notice newest' : 'notice'} data-testid={`notice-${n.source}`}>
          <span>{n.text}</span>
          <button type="button" onClick={() => dismiss(n.id)} aria-label="dismiss" title="Dismiss">
            ×
          </button>
        </div>
      ))}
    </div>
  );
}
