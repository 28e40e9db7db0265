import { Component, type ReactNode } from 'react';

interface Props {
  children: ReactNode;
}

/** Shows why the 3D view failed (no WebGL, lost context, a render error) instead of a blank page. */
export class ViewerErrorBoundary extends Component<Props, { message: string | null }> {
  state = { message: null as string | null };

  static getDerivedStateFromError(error: unknown) {
    return { message: error instanceof Error ? error.message : String(error) };
  }

  render() {
    if (this.state.message) {
      return (
        <div className="viewer-message" role="alert" data-testid="viewer-error">
          The 3D view cannot be shown: {this.state.message}
        </div>
      );
    }
    return this.props.children;
  }
}
