# plant: filled by later issues
