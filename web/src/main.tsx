import { StrictMode } from 'react';
import { createRoot } from 'react-dom/client';
import { appController } from './app/app-controller';
import { installTestHook } from './testing/test-hook';
import { App } from './ui/App';
import './ui/app.css';

appController.startSolver();
installTestHook(appController);

createRoot(document.getElementById('root')!).render(
  <StrictMode>
    <App />
  </StrictMode>,
);
