# control: filled by later issues
